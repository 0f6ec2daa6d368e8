// The joint's contact map: each triangle of the surface takes the state of the nearest smooth
// joint; the contact-area ratio is the share of the shared surface in contact.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "joint/contact_map.hpp"
#include "surface/locator.hpp"
#include "surface/synthetic.hpp"

namespace rj {
namespace {

constexpr double mm = 1e-3;

// A symmetric saw-tooth, 20 x 8 mm, teeth of 4 mm at 20 degrees, meshed at 0.25 mm; joint
// points on a 0.5 mm grid over it, in contact where the surface faces +x (rises along x), as
// when a rigid upper wall rides up the faces that face the shear.
struct Teeth {
  TriangleMesh mesh;
  std::vector<Vec3> points;
  std::vector<char> facing;
};

Teeth sawtooth_with_joints() {
  SyntheticSpec s;
  s.kind = SyntheticKind::sawtooth;
  s.length = 20 * mm;
  s.width = 8 * mm;
  s.resolution = 0.25 * mm;
  s.angle = 20 * std::numbers::pi / 180;
  s.wavelength = 4 * mm;
  Teeth t;
  t.mesh = make_synthetic_surface(s);
  const SurfaceLocator on(t.mesh);
  for (double y = -3.75 * mm; y < 4 * mm; y += 0.5 * mm)
    for (double x = -9.8 * mm; x < 10 * mm; x += 0.5 * mm) {
      const auto hit = on.under(x, y);
      t.points.emplace_back(x, y, hit->z);
      t.facing.push_back(hit->normal.x() < 0); // rises along +x
    }
  return t;
}

TEST(ContactMap, RigidMatedSawToothShearedTouchesOnHalfItsFaces) {
  const Teeth t = sawtooth_with_joints();
  const PlanRectangle all{0, 0, 20 * mm, 8 * mm};
  // Mated: every joint touches, the whole surface is in contact.
  const ContactMap mated =
      contact_map(t.mesh, t.points, std::vector<char>(t.points.size(), 1), all, 1 * mm);
  EXPECT_NEAR(mated.ratio(), 1.0, 1e-12);
  EXPECT_NEAR(mated.area_shared, t.mesh.total_area(), 1e-12);
  // Sheared: only the faces facing the shear touch, half of the area of equal faces.
  const ContactMap sheared = contact_map(t.mesh, t.points, t.facing, all, 1 * mm);
  EXPECT_NEAR(sheared.ratio(), 0.5, 0.02);
  // And it is those faces: every triangle in contact faces the shear, and the other way round,
  // but for the triangles at the ridges and valleys, whose nearest joint is on the other face.
  size_t agree = 0;
  for (size_t k = 0; k < t.mesh.triangle_count(); ++k) {
    const bool faces = t.mesh.area_vector(k).x() < 0;
    agree += (sheared.state[k] == 1) == faces;
  }
  EXPECT_GT(static_cast<double>(agree) / t.mesh.triangle_count(), 0.9);
}

TEST(ContactMap, OnlyTheSharedFootprintCountsAndAFarJointIsNoContact) {
  const Teeth t = sawtooth_with_joints();
  // The shared part after 5 mm of shear: x from -5 to 10 mm; the rest is -1 and not counted.
  const PlanRectangle shared{2.5 * mm, 0, 15 * mm, 8 * mm};
  const ContactMap map =
      contact_map(t.mesh, t.points, std::vector<char>(t.points.size(), 1), shared, 1 * mm);
  EXPECT_NEAR(map.area_shared, 0.75 * t.mesh.total_area(), 0.01 * t.mesh.total_area());
  for (size_t k = 0; k < t.mesh.triangle_count(); ++k) {
    const double x =
        (t.mesh.corner(k, 0).x() + t.mesh.corner(k, 1).x() + t.mesh.corner(k, 2).x()) / 3;
    EXPECT_EQ(map.state[k] == -1, x < -5 * mm) << k;
  }
  // With the joints of x > 0 gone (the walls parted there), that half is out of contact but
  // for the strip within reach (1 mm) of the last joints, at x = -0.3 mm: 10.7 of 20 mm.
  std::vector<Vec3> left;
  for (const Vec3& p : t.points)
    if (p.x() < 0) left.push_back(p);
  const ContactMap half = contact_map(t.mesh, left, std::vector<char>(left.size(), 1),
                                      PlanRectangle{0, 0, 20 * mm, 8 * mm}, 1 * mm);
  EXPECT_NEAR(half.ratio(), 10.7 / 20, 0.01);
  EXPECT_THROW(contact_map(t.mesh, left, {}, shared, 1 * mm), std::invalid_argument);
  EXPECT_THROW(contact_map(t.mesh, left, std::vector<char>(left.size(), 1), shared, 0),
               std::invalid_argument);
}

} // namespace
} // namespace rj
