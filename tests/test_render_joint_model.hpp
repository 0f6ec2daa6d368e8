#pragma once
// A small jointed model for the image and ParaView tests: two layers of 6 x 4 particles
// (radius 1 mm, 2 mm apart; centres at z = -1 mm below a flat joint at z = 0 and +1 mm above
// it), a smooth joint between each particle and the one above it (states cycling through
// open, sticking, sliding, bonded), bonds between neighbours of the lower layer, and the joint
// surface as 3 x 2 squares of 4 mm, each split into two triangles.
#include <memory>

#include "joint/joint_surface.hpp"
#include "model/model.hpp"

namespace rj::test {

constexpr int kNx = 6, kNy = 4;
constexpr double kR = 1e-3;

inline double grid_x(int i) {
  return (-5.0 + 2.0 * i) * 1e-3;
}
inline double grid_y(int j) {
  return (-3.0 + 2.0 * j) * 1e-3;
}
// Index of the particle at column i, row j, layer k (0 below, 1 above); ids equal indices.
inline uint32_t particle_at(int i, int j, int k) {
  return static_cast<uint32_t>(k * kNx * kNy + j * kNx + i);
}

// The flat joint surface: squares of 4 mm over x in [-6, 6] mm, y in [-4, 4] mm; square
// (a, b) is triangles 2 (b * 3 + a) and 2 (b * 3 + a) + 1.
inline TriangleMesh flat_joint() {
  TriangleMesh mesh;
  for (int b = 0; b <= 2; ++b)
    for (int a = 0; a <= 3; ++a)
      mesh.vertices.emplace_back((-6.0 + 4 * a) * 1e-3, (-4.0 + 4 * b) * 1e-3, 0.0);
  auto v = [](int a, int b) { return static_cast<uint32_t>(b * 4 + a); };
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 3; ++a) {
      mesh.triangles.push_back({v(a, b), v(a + 1, b), v(a + 1, b + 1)});
      mesh.triangles.push_back({v(a, b), v(a + 1, b + 1), v(a, b + 1)});
    }
  return mesh;
}

inline JointState state_of_joint(size_t k) {
  return static_cast<JointState>(k % 4);
}

inline Model joint_model() {
  Model m;
  m.material.density = 2650.0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const uint32_t p =
            m.particles.add(Vec3(grid_x(i), grid_y(j), k == 0 ? -kR : kR), kR, 2650.0);
        m.particles.side[p] = k == 0 ? -1 : 1;
        m.particles.joint_distance[p] = kR;
      }
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      SmoothJoint sj;
      sj.i = particle_at(i, j, 0);
      sj.j = particle_at(i, j, 1);
      sj.normal = Vec3::UnitZ();
      sj.state = state_of_joint(m.smooth_joints.size());
      sj.bonded = sj.state == JointState::bonded;
      sj.normal_force = sj.state == JointState::open ? 0.0 : 10.0 + m.smooth_joints.size();
      sj.shear_force = Vec3(sj.state == JointState::sliding ? 3.0 : 1.0, 0.0, 0.0);
      m.smooth_joints.push_back(sj);
    }
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i + 1 < kNx; ++i) {
      ParallelBond b;
      b.i = particle_at(i, j, 0);
      b.j = particle_at(i + 1, j, 0);
      b.normal_force = 100.0 * (i + 1);
      b.shear_force = Vec3(0, 0, 2.0);
      b.tensile_strength = 5e6;
      b.shear_strength = 8e6;
      b.broken = i == 0 && j == 0 ? CrackMode::tension : CrackMode::none;
      m.bonds.push_back(b);
    }
  m.joint = std::make_shared<const JointSurface>(flat_joint());
  return m;
}

inline Crack crack_at(const Vec3& p, CrackMode mode, double size = 0.6e-3,
                      const Vec3& normal = Vec3::UnitZ()) {
  Crack c;
  c.position = p;
  c.normal = normal;
  c.size = size;
  c.mode = mode;
  return c;
}

} // namespace rj::test
