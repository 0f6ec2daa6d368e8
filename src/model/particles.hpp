#pragma once
// Rigid spheres as a structure of arrays: the kernels stream through each array.
#include <cstdint>
#include <span>
#include <vector>

#include "contact/vec.hpp"

namespace rj {

enum ParticleFlag : uint8_t {
  fixed_motion = 1, // velocity and spin prescribed, not integrated
  gouge = 2,        // lost its last bond during the run: a free grain, meeting every particle
                    // it touches from then on by ordinary contacts
};

struct Particles {
  std::vector<Vec3> x;         // position (m)
  std::vector<Vec3> v;         // velocity (m/s), held at the half step
  std::vector<Vec3> w;         // angular velocity (rad/s)
  std::vector<Vec3> f;         // force of the current step (N)
  std::vector<Vec3> t;         // moment of the current step (N m)
  std::vector<Vec3> x0;        // position when the model was made (displacement reference; in
                               // a jointed specimen, when the joint was inserted: smooth joints
                               // measure their normal overlap from it, so it is never reset)
  std::vector<Vec3> x_ref;     // position at the last neighbour-list build
  std::vector<double> r;       // radius (m)
  std::vector<double> mass;    // inertial mass (kg); may be scaled for quasi-static runs
  std::vector<double> inertia; // inertial moment of inertia (kg m2)
  std::vector<uint32_t> id;    // stable identity; indices change when particles are reordered
  std::vector<uint8_t> flags;
  std::vector<int8_t> side; // side of the joint: -1 below, +1 above, 0 none
  // Distance from the joint surface when the joint was inserted (m, >= 0).
  std::vector<double> joint_distance;

  size_t size() const { return x.size(); }
  // Adds a sphere at rest with the mass and inertia of a solid sphere of the given density.
  uint32_t add(const Vec3& position, double radius, double density);
  // Reorders every array: new index k holds what was at old index order[k].
  void permute(std::span<const uint32_t> order);
  // Removes the particles whose keep flag is false (keeps order); returns old->new index map
  // with UINT32_MAX for removed ones.
  std::vector<uint32_t> remove_unless(const std::vector<bool>& keep);
  // Sets mass and inertia of particle k from its radius and a density.
  void set_density(size_t k, double density);
};

} // namespace rj
