#pragma once
// Whether two models are in the same state to the bit: the checks of determinism, restarts and
// decomposition.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "model/model.hpp"

namespace rj::test {

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The particles' identities, motion and loads, every bond's fields (not its padding), the
// cracks in their order, the walls, the step and the time.
inline void expect_identical(const Model& a, const Model& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_TRUE(same_bits(a.particles.id, b.particles.id));
  EXPECT_TRUE(same_bits(a.particles.x, b.particles.x));
  EXPECT_TRUE(same_bits(a.particles.v, b.particles.v));
  EXPECT_TRUE(same_bits(a.particles.w, b.particles.w));
  EXPECT_TRUE(same_bits(a.particles.f, b.particles.f));
  ASSERT_EQ(a.bonds.size(), b.bonds.size());
  for (size_t k = 0; k < a.bonds.size(); ++k) {
    const ParallelBond &x = a.bonds[k], &y = b.bonds[k];
    ASSERT_EQ(x.i, y.i) << k;
    ASSERT_EQ(x.j, y.j) << k;
    ASSERT_EQ(x.broken, y.broken) << k;
    ASSERT_TRUE(same_bits(
        std::vector<double>{x.normal_force, x.twist_moment, x.tensile_strength, x.shear_strength},
        std::vector<double>{y.normal_force, y.twist_moment, y.tensile_strength, y.shear_strength}))
        << k;
    ASSERT_TRUE(same_bits(std::vector<Vec3>{x.shear_force, x.bending_moment},
                          std::vector<Vec3>{y.shear_force, y.bending_moment}))
        << k;
  }
  ASSERT_EQ(a.cracks.size(), b.cracks.size());
  for (size_t k = 0; k < a.cracks.size(); ++k) {
    EXPECT_EQ(a.cracks[k].id_i, b.cracks[k].id_i) << k;
    EXPECT_EQ(a.cracks[k].id_j, b.cracks[k].id_j) << k;
    EXPECT_EQ(a.cracks[k].step, b.cracks[k].step) << k;
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (size_t w = 0; w < a.walls.size(); ++w) {
    EXPECT_EQ(std::memcmp(a.walls[w].point.data(), b.walls[w].point.data(), 24), 0);
    EXPECT_EQ(std::memcmp(a.walls[w].force.data(), b.walls[w].force.data(), 24), 0);
  }
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.last_build_step, b.last_build_step);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
}

} // namespace rj::test
