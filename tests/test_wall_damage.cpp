// Damage on each wall's own surface: a crack goes to the wall of its particles, at the place its
// bond had when the joint was inserted, however far the upper block has travelled since.
#include <gtest/gtest.h>

#include "joint/damage.hpp"
#include "surface/locator.hpp"
#include "test_render_joint_model.hpp"

namespace rj {
namespace {

// The crack of the bond between particles a and b, where it broke (their current positions).
Crack crack_between(const Model& m, uint32_t a, uint32_t b, CrackMode mode) {
  Crack c = test::crack_at(0.5 * (m.particles.x[a] + m.particles.x[b]), mode);
  c.id_i = m.particles.id[a];
  c.id_j = m.particles.id[b];
  return c;
}

TEST(WallDamage, CracksGoToTheirWallAtTheirPlaceOnIt) {
  Model m = test::joint_model();
  const TriangleMesh& mesh = m.joint->mesh;
  m.particles.x0 = m.particles.x;
  // The upper block has been sheared 4 mm along +x (one square of the surface).
  const double ds = 4e-3;
  for (size_t k = 0; k < m.particles.size(); ++k)
    if (m.particles.side[k] > 0) m.particles.x[k] += Vec3(ds, 0, 0);
  using test::particle_at;
  // Lower wall: between the particles at x = -5 and -3 mm, y = -3 mm, over (-4, -3) mm.
  m.cracks.push_back(
      crack_between(m, particle_at(0, 0, 0), particle_at(1, 0, 0), CrackMode::tension));
  // Upper wall: its bond between the particles at x = 1 and 3 mm, y = 1 mm (reference) broke
  // after the shear, at x = 6 mm: it belongs over (2, 1) mm, not over (6, 1) mm at the
  // surface's edge.
  m.cracks.push_back(
      crack_between(m, particle_at(3, 2, 1), particle_at(4, 2, 1), CrackMode::shear));
  ASSERT_NEAR(m.cracks.back().position.x(), 6e-3, 1e-12);
  // A bonded smooth joint that broke marks both walls, over (-1, -1) mm (where its lower
  // particle is: the upper one has moved on).
  Crack across = crack_between(m, particle_at(2, 1, 0), particle_at(2, 1, 1), CrackMode::shear);
  across.on_joint = true;
  m.cracks.push_back(across);
  // A crack of a particle that no longer exists counts for neither.
  Crack lost = m.cracks.front();
  lost.id_i = 999;
  m.cracks.push_back(lost);

  const WallCrackCounts w = wall_crack_counts(m, 4e-3);
  ASSERT_EQ(w.lower.size(), mesh.triangle_count());
  auto under = [&](double x, double y) {
    const auto hit = SurfaceLocator(mesh).under(x, y);
    return static_cast<size_t>(hit->triangle);
  };
  const size_t lower_t = under(-4e-3, -3e-3), upper_t = under(2e-3, 1e-3),
               joint_t = under(-1e-3, -1e-3);
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    EXPECT_EQ(w.lower[t], (t == lower_t) + (t == joint_t)) << t;
    EXPECT_EQ(w.upper[t], (t == upper_t) + (t == joint_t)) << t;
  }
  // Binned where it broke, the upper crack would have marked the triangle at (6, 1) mm.
  const std::vector<int64_t> where_it_broke = crack_counts(mesh, m.cracks, 4e-3);
  EXPECT_EQ(where_it_broke[upper_t], 0);
  EXPECT_THROW(wall_crack_counts(Model{}, 4e-3), std::invalid_argument);
}

} // namespace
} // namespace rj
