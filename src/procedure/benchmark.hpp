#pragma once
// The engine benchmark: a bonded dense random packing compressed uniaxially between platens.
#include <cstdint>
#include <functional>
#include <string>

#include "procedure/pack.hpp"
#include "solve/slab.hpp"

namespace rj {

struct BenchmarkSpec {
  size_t particles = 20000;
  int64_t steps = 2000;
  int threads = 0; // 0: OpenMP's default
  double ratio = 1.66;
  double bond_gap = 0.6; // bonding gap tolerance, as a fraction of rmin (coordination about 9)
  uint64_t seed = 1;
  double strain_per_step = 1e-7; // axial strain of the platens per step (quasi-static)
  std::string packing_file; // if set: load the bonded packing from it, or make and save it there
  std::function<void()> before_timing; // called just before the timed loop (measurements)
  std::function<void()> after_timing;  // and just after it, before the model is gathered or saved
  // With several processes: the model is cut into one slab per process (solve/slab.hpp), and
  // every process calls run_benchmark with its links.
  const SlabLinks* slabs = nullptr;
  std::string save_to; // if set: the whole model's state at the end (by the first process)
};

struct BenchmarkResult {
  size_t particles = 0;
  double bonds_per_particle = 0.0; // bonds / particles
  double coordination = 0.0;       // 2 bonds / particles
  double pairs_per_particle = 0.0;
  int64_t steps = 0;
  int threads = 0;
  double genesis_s = 0.0;
  double wall_s = 0.0; // the timed compression loop only
  double particle_steps_per_s = 0.0;
  size_t cracks = 0;
  double axial_stress_pa = 0.0; // on the top platen at the end
  int64_t neighbor_builds = 0;
  int slabs = 1;
  // With slabs: what all ranks receive each step, summed: ghost particles (9 doubles each),
  // and bytes (the ghosts', and every rank's copy of all wall contacts, 44 bytes each), at
  // the end of the run.
  size_t ghost_particles = 0;
  size_t halo_bytes_per_step = 0;
};

BenchmarkResult run_benchmark(const BenchmarkSpec& spec, const Progress& progress = {});

// A typical granite-like micro-property set for the benchmark and demos.
Material benchmark_material();

} // namespace rj
