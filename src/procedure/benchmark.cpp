#include "procedure/benchmark.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <omp.h>

#include "procedure/bonding.hpp"
#include "procedure/compression.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"
#include "solve/slab.hpp"
#include "state/model_state.hpp"

namespace rj {

Material benchmark_material() {
  Material m;
  m.density = 2650.0;
  m.contact.modulus = 50e9;
  m.contact.stiffness_ratio = 2.5;
  m.contact.friction = 0.0;
  m.bond.radius_multiplier = 1.0;
  m.bond.modulus = 50e9;
  m.bond.stiffness_ratio = 2.5;
  m.bond.tensile_mean = 150e6;
  m.bond.tensile_std = 30e6;
  m.bond.shear_mean = 150e6;
  m.bond.shear_std = 30e6;
  m.damping = 0.7;
  return m;
}

BenchmarkResult run_benchmark(const BenchmarkSpec& spec, const Progress& progress) {
  if (spec.threads > 0) omp_set_num_threads(spec.threads);
  BenchmarkResult out;
  out.threads = omp_get_max_threads();
  const auto t0 = std::chrono::steady_clock::now();

  BoxPacking pack;
  pack.rmin = 1e-3;
  pack.ratio = spec.ratio;
  pack.seed = spec.seed;
  const double porosity = pack.porosity;
  const double rmax = pack.rmin * pack.ratio;
  const double edge = std::cbrt(static_cast<double>(spec.particles) *
                                mean_sphere_volume(pack.rmin, rmax) / (1.0 - porosity));
  pack.size = Vec3(edge, edge, 2.0 * edge) / std::cbrt(2.0);
  Model m;
  if (!spec.packing_file.empty() && std::filesystem::exists(spec.packing_file)) {
    m = load_model(spec.packing_file);
    if (progress) progress("loaded the bonded packing " + spec.packing_file);
  } else {
    m = pack_box(benchmark_material(), pack, nullptr, progress);
    install_bonds(m, spec.bond_gap * pack.rmin);
    if (!spec.packing_file.empty() && (!spec.slabs || spec.slabs->index == 0))
      save_model(spec.packing_file, m);
  }
  start_platen_compression(m, spec.strain_per_step);
  const auto t1 = std::chrono::steady_clock::now();
  out.genesis_s = std::chrono::duration<double>(t1 - t0).count();
  if (progress) progress("genesis done; timing the compression");

  if (spec.before_timing) spec.before_timing();
  int64_t builds = 0;
  if (spec.slabs && spec.slabs->count > 1) {
    // The lists are built as the first step would build them, then each process steps its
    // slab; the whole model is gathered afterwards, untimed.
    builds += update_neighbors(m) ? 1 : 0;
    Slab slab = cut_slab(m, spec.slabs->index, spec.slabs->count);
    for (int64_t s = 0; s < spec.steps; ++s) {
      const int64_t before = slab.model.last_build_step;
      step(slab, *spec.slabs);
      builds += slab.model.last_build_step != before ? 1 : 0;
    }
    const auto t2 = std::chrono::steady_clock::now();
    out.wall_s = std::chrono::duration<double>(t2 - t1).count();
    if (spec.after_timing) spec.after_timing();
    const uint64_t mine[2] = {slab.receive_previous.size() + slab.receive_next.size(),
                              slab.model.interactions.wall_contacts.size()};
    std::vector<char> bytes(sizeof(mine));
    std::memcpy(bytes.data(), mine, sizeof(mine));
    size_t walls = 0;
    for (const std::vector<char>& part : spec.slabs->gather_all(bytes)) {
      uint64_t theirs[2];
      std::memcpy(theirs, part.data(), sizeof(theirs));
      out.ghost_particles += theirs[0];
      walls += theirs[1];
    }
    out.halo_bytes_per_step = out.ghost_particles * 9 * sizeof(double) +
                              walls * 44 * static_cast<size_t>(spec.slabs->count);
    m = gather_whole(slab, *spec.slabs);
    out.slabs = spec.slabs->count;
  } else {
    for (int64_t s = 0; s < spec.steps; ++s) {
      const int64_t before = m.last_build_step;
      step(m);
      builds += m.last_build_step != before ? 1 : 0;
    }
    const auto t2 = std::chrono::steady_clock::now();
    out.wall_s = std::chrono::duration<double>(t2 - t1).count();
    if (spec.after_timing) spec.after_timing();
  }
  if (!spec.save_to.empty() && (!spec.slabs || spec.slabs->index == 0)) save_model(spec.save_to, m);
  out.particles = m.particles.size();
  out.steps = spec.steps;
  out.particle_steps_per_s = static_cast<double>(out.particles) * spec.steps / out.wall_s;
  size_t intact = 0;
  for (const ParallelBond& b : m.bonds) intact += b.intact() ? 1 : 0;
  out.bonds_per_particle = static_cast<double>(m.bonds.size()) / out.particles;
  out.coordination = 2.0 * intact / out.particles;
  out.pairs_per_particle = static_cast<double>(m.interactions.pairs.size()) / out.particles;
  out.cracks = m.cracks.size();
  out.axial_stress_pa = platen_stress(m);
  out.neighbor_builds = builds;
  return out;
}

} // namespace rj
