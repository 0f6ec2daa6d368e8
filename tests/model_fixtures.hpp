#pragma once
// Small models for the verification tests.
#include <filesystem>
#include <string>
#include <unistd.h>

#include "model/model.hpp"
#include "procedure/benchmark.hpp"
#include "procedure/bonding.hpp"
#include "procedure/compression.hpp"
#include "procedure/pack.hpp"
#include "solve/neighbors.hpp"

namespace rj::test {

inline Material stiff_rock() {
  Material m;
  m.density = 2650.0;
  m.contact.modulus = 2e9;
  m.contact.stiffness_ratio = 2.0;
  m.contact.friction = 0.5;
  m.bond.radius_multiplier = 1.0;
  m.bond.modulus = 2e9;
  m.bond.stiffness_ratio = 2.0;
  m.bond.tensile_mean = 1e300;
  m.bond.shear_mean = 1e300;
  m.damping = 0.0;
  return m;
}

// Two spheres on the z axis, i at the origin, j above it at centre distance `distance`.
inline Model two_spheres(double ri, double rj, double distance, const Material& mat) {
  Model m;
  m.material = mat;
  m.particles.add(Vec3::Zero(), ri, mat.density);
  m.particles.add(Vec3(0, 0, distance), rj, mat.density);
  m.reorder = false;
  return m;
}

// A simple cubic lattice of nx x ny x nz spheres of radius r touching their neighbours, from
// the origin, bonded where they touch.
inline Model bonded_lattice(int nx, int ny, int nz, double r, const Material& mat) {
  Model m;
  m.material = mat;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.particles.add(Vec3((2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r), r, mat.density);
  install_bonds(m, 0.01 * r);
  return m;
}

inline void add_bond(Model& m, uint32_t i, uint32_t j, double tensile, double shear) {
  ParallelBond b;
  b.i = i;
  b.j = j;
  b.tensile_strength = tensile;
  b.shear_strength = shear;
  m.bonds.push_back(b);
  invalidate_neighbors(m);
}

// This process's scratch folder, named after the test file, removed when the process ends
// (every test is a process of its own under ctest).
inline std::filesystem::path scratch_dir(const std::string& name) {
  struct Scratch {
    std::filesystem::path path;
    explicit Scratch(const std::string& n)
        : path(std::filesystem::temp_directory_path() / (n + "_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Scratch() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Scratch scratch(name);
  return scratch.path;
}

// A bonded packing of about 3,000 particles (26 x 26 x 52 mm, Rmin 1 mm, seed 7) whose platens
// compress it fast enough that bonds break within 2,000 steps.
inline Model packing_under_fast_compression(double bond_gap) {
  BoxPacking spec;
  spec.rmin = 1e-3;
  spec.size = Vec3(0.026, 0.026, 0.052);
  spec.seed = 7;
  spec.expansion_stages = 10;
  spec.steps_per_stage = 100;
  spec.max_settle_steps = 3000;
  Model m = pack_box(benchmark_material(), spec);
  install_bonds(m, bond_gap);
  start_platen_compression(m, 2e-6);
  return m;
}

} // namespace rj::test
