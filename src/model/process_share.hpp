#pragma once
// The share of a job's independent tasks (the runs of a series, the seeds of a calibration
// trial) that this process runs when several processes run the job together (MPI ranks; see
// tools/common/ranks.hpp). Task k belongs to process k mod count. The library knows nothing of
// MPI: the tool gives the index, the count and the two collective operations, which every
// process calls at the same points.
#include <cstddef>
#include <functional>
#include <vector>

namespace rj {

struct ProcessShare {
  int index = 0; // this process, in [0, count)
  int count = 1;

  bool alone() const { return count <= 1; }
  bool mine(size_t task) const {
    return static_cast<int>(task % static_cast<size_t>(count)) == index;
  }

  // Every process waits until all have arrived.
  std::function<void()> barrier;
  // values holds `block` doubles per task; each process has filled the blocks of its own
  // tasks, and on return every block holds its owner's values, in every process.
  std::function<void(std::vector<double>& values, size_t block)> gather_tasks;
};

} // namespace rj
