#pragma once
// The processes a tool runs in: MPI ranks when rockjoint is built with -DROCKJOINT_MPI=ON and
// started by mpirun or srun, else this process alone. rj-shear shares a series' runs and
// rj-calibrate a trial's seeds between them (rj::ProcessShare); every rank runs its own
// OpenMP threads.
#include "model/process_share.hpp"
#include "solve/slab.hpp"

namespace rj::cli {

class Ranks {
public:
  // MPI_Init (with MPI). Constructed in main, before rj::cli::run, so that it outlives the
  // tool's body and its errors.
  Ranks(int& argc, char**& argv);
  ~Ranks(); // MPI_Finalize
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  // Throws when a launcher started several processes and this build has no MPI: each would
  // run the whole job into the same folder.
  void check() const;

  int index() const { return share_.index; }
  int count() const { return share_.count; }
  bool first() const { return share_.index == 0; }
  // Every rank waits for all (MPI_Barrier); nothing alone.
  void barrier() const {
    if (share_.barrier) share_.barrier();
  }
  // The share with MPI's collectives (MPI_Barrier, MPI_Allgatherv).
  const ProcessShare& share() const { return share_; }

  // The links between the slabs of one model, one slab per rank (MPI_Isend and MPI_Recv with
  // the neighbouring ranks, MPI_Allgatherv); alone, a single slab's.
  SlabLinks slab_links() const;

  // Ends every rank (MPI_Abort) after an error in one, which the others would wait for at
  // their next collective; does nothing alone.
  static void abort_all(int code);

private:
  ProcessShare share_;
  int launched_ = 1; // processes started, by the launcher's environment
};

} // namespace rj::cli
