#include "common/ranks.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef RJ_WITH_MPI
#include <mpi.h>
#endif

namespace rj::cli {

namespace {

#ifndef RJ_WITH_MPI
// The number of processes a launcher started, from the environment Open MPI, MPICH and Slurm
// set: a tool built without MPI can then say so instead of running the same job in each.
int launched_processes() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 1;
}
#endif

#ifdef RJ_WITH_MPI
bool several_ranks = false;

void gather_tasks(std::vector<double>& values, size_t block, int index, int count) {
  const size_t tasks = block > 0 ? values.size() / block : 0;
  // Each rank sends its own tasks' blocks in task order; task k belongs to rank k mod count.
  std::vector<int> counts(count, 0), displs(count, 0);
  for (size_t k = 0; k < tasks; ++k) counts[k % count] += static_cast<int>(block);
  for (int r = 1; r < count; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> mine;
  for (size_t k = static_cast<size_t>(index); k < tasks; k += static_cast<size_t>(count))
    mine.insert(mine.end(), values.begin() + static_cast<long>(k * block),
                values.begin() + static_cast<long>((k + 1) * block));
  std::vector<double> all(values.size());
  MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), counts.data(),
                 displs.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  std::vector<size_t> next(count, 0);
  for (size_t k = 0; k < tasks; ++k) {
    const int r = static_cast<int>(k % count);
    std::copy_n(all.begin() + displs[r] + static_cast<long>(next[r]), block,
                values.begin() + static_cast<long>(k * block));
    next[r] += block;
  }
}

// Sends to the neighbouring ranks and receives what they send, whatever its length.
std::pair<std::vector<double>, std::vector<double>>
swap_with_neighbours(const std::vector<double>& to_previous, const std::vector<double>& to_next,
                     int index, int count) {
  constexpr int tag = 17;
  MPI_Request sent[2];
  int sends = 0;
  if (index > 0)
    MPI_Isend(to_previous.data(), static_cast<int>(to_previous.size()), MPI_DOUBLE, index - 1, tag,
              MPI_COMM_WORLD, &sent[sends++]);
  if (index + 1 < count)
    MPI_Isend(to_next.data(), static_cast<int>(to_next.size()), MPI_DOUBLE, index + 1, tag,
              MPI_COMM_WORLD, &sent[sends++]);
  auto receive = [](int from) {
    MPI_Status status;
    MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
    int n = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &n);
    std::vector<double> got(static_cast<size_t>(n));
    MPI_Recv(got.data(), n, MPI_DOUBLE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return got;
  };
  std::pair<std::vector<double>, std::vector<double>> got;
  if (index > 0) got.first = receive(index - 1);
  if (index + 1 < count) got.second = receive(index + 1);
  MPI_Waitall(sends, sent, MPI_STATUSES_IGNORE);
  return got;
}

std::vector<std::vector<char>> gather_all(const std::vector<char>& mine, int count) {
  const int size = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<size_t>(count)), displs(static_cast<size_t>(count), 0);
  MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < count; ++r) displs[r] = displs[r - 1] + sizes[r - 1];
  std::vector<char> all(static_cast<size_t>(displs[count - 1] + sizes[count - 1]));
  MPI_Allgatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), displs.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  std::vector<std::vector<char>> out(static_cast<size_t>(count));
  for (int r = 0; r < count; ++r)
    out[r].assign(all.begin() + displs[r], all.begin() + displs[r] + sizes[r]);
  return out;
}
#endif

} // namespace

SlabLinks Ranks::slab_links() const {
  SlabLinks links;
  links.index = share_.index;
  links.count = share_.count;
#ifdef RJ_WITH_MPI
  if (share_.count > 1) {
    links.swap_with_neighbours = [index = share_.index,
                                  count = share_.count](const std::vector<double>& to_previous,
                                                        const std::vector<double>& to_next) {
      return swap_with_neighbours(to_previous, to_next, index, count);
    };
    links.gather_all = [count = share_.count](const std::vector<char>& mine) {
      return gather_all(mine, count);
    };
    return links;
  }
#endif
  links.swap_with_neighbours = [](const std::vector<double>&, const std::vector<double>&) {
    return std::pair<std::vector<double>, std::vector<double>>{};
  };
  links.gather_all = [](const std::vector<char>& mine) {
    return std::vector<std::vector<char>>{mine};
  };
  return links;
}

Ranks::Ranks(int& argc, char**& argv) {
#ifdef RJ_WITH_MPI
  // Each rank runs OpenMP threads; only the main thread calls MPI (outside the parallel
  // regions of the step).
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &share_.index);
  MPI_Comm_size(MPI_COMM_WORLD, &share_.count);
  several_ranks = share_.count > 1;
  if (several_ranks) {
    share_.barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
    share_.gather_tasks = [index = share_.index, count = share_.count](std::vector<double>& v,
                                                                       size_t block) {
      gather_tasks(v, block, index, count);
    };
  }
#else
  (void)argc, (void)argv;
  launched_ = launched_processes();
#endif
}

void Ranks::check() const {
  if (launched_ > 1 && share_.count == 1)
    throw std::runtime_error("started as " + std::to_string(launched_) +
                             " processes, but this rockjoint is built without MPI: rebuild "
                             "with -DROCKJOINT_MPI=ON, or run one process");
}

Ranks::~Ranks() {
#ifdef RJ_WITH_MPI
  MPI_Finalize();
#endif
}

void Ranks::abort_all(int code) {
#ifdef RJ_WITH_MPI
  if (several_ranks) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)code;
#endif
}

} // namespace rj::cli
