#pragma once
// Small models for the verification tests.
#include "model/model.hpp"
#include "procedure/bonding.hpp"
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

} // namespace rj::test
