// The joint's contact map: a triangle is in contact where the two walls over it, each moved by
// the mean displacement of its grains around it, are closer than a tolerance; the contact-area
// ratio is the share of the shared surface in contact.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "joint/contact_map.hpp"
#include "joint/joint_surface.hpp"
#include "surface/synthetic.hpp"

namespace rj {
namespace {

constexpr double mm = 1e-3;

// A symmetric saw-tooth, 20 x 8 mm, teeth of 4 mm at 20 degrees, meshed at 0.25 mm (valleys
// and ridges on the mesh's lines); each wall's grains on a 0.5 mm grid over it.
constexpr double L = 4 * mm;
const double dip = 20 * std::numbers::pi / 180;

JointSurface sawtooth() {
  SyntheticSpec s;
  s.kind = SyntheticKind::sawtooth;
  s.length = 20 * mm;
  s.width = 8 * mm;
  s.resolution = 0.25 * mm;
  s.angle = dip;
  s.wavelength = L;
  return JointSurface(make_synthetic_surface(s));
}

// A wall's grains, all moved by u (m); `where` picks the grains by their place at insertion.
std::vector<WallGrain> grains(const Vec3& u, bool (*where)(const Vec3&) = nullptr) {
  std::vector<WallGrain> g;
  for (double y = -3.75 * mm; y < 4 * mm; y += 0.5 * mm)
    for (double x = -9.75 * mm; x < 10 * mm; x += 0.5 * mm)
      if (!where || where(Vec3(x, y, 0))) g.push_back({Vec3(x, y, 0) + u, u});
  return g;
}

bool faces_the_shear(const TriangleMesh& mesh, size_t t) {
  return mesh.area_vector(t).x() < 0;
}

const ContactMapping mapping{1 * mm, 1e-6};

TEST(ContactMap, RigidMatedSawToothShearedTouchesOnHalfItsFaces) {
  const JointSurface teeth = sawtooth();
  const PlanRectangle all{0, 0, 20 * mm, 8 * mm};
  const std::vector<WallGrain> lower = grains(Vec3::Zero());
  // Mated: the whole surface is in contact.
  const ContactMap mated = contact_map(teeth, lower, grains(Vec3::Zero()), all, mapping);
  EXPECT_NEAR(mated.ratio(), 1.0, 1e-12);
  EXPECT_NEAR(mated.area_shared, teeth.mesh.total_area(), 1e-12);
  // Sheared by ds up the faces that face the shear (+x): the upper block's faces now lie over
  // the lower's from ds past each valley to the ridge, 1 - 2 ds / L of those faces, and the lee
  // faces have parted: half the surface once sheared, then less.
  for (double ds : {0.05 * mm, 0.5 * mm, 1.0 * mm, 1.5 * mm}) {
    const Vec3 up(ds, 0, std::tan(dip) * ds);
    const ContactMap sheared = contact_map(teeth, lower, grains(up), all, mapping);
    const double expected = 0.5 * (1 - 2 * ds / L);
    // At 0.05 mm the edge of contact falls inside a triangle's row (0.25 mm of 2 mm faces).
    EXPECT_NEAR(sheared.ratio(), expected, ds < 0.25 * mm ? 0.5 * 0.25 / 2 : 1e-9) << ds;
    for (size_t k = 0; k < teeth.mesh.triangle_count(); ++k)
      if (sheared.state[k] == 1) {
        EXPECT_TRUE(faces_the_shear(teeth.mesh, k)) << ds << " " << k;
      }
  }
  EXPECT_GT(
      contact_map(teeth, lower, grains(Vec3(0.05 * mm, 0, std::tan(dip) * 0.05 * mm)), all, mapping)
          .ratio(),
      0.45);
}

TEST(ContactMap, EachWallMovesWithTheMeanOfItsGrainsAroundTheTriangle) {
  const JointSurface teeth = sawtooth();
  const TriangleMesh& mesh = teeth.mesh;
  const std::vector<WallGrain> lower = grains(Vec3::Zero());
  auto centroid_x = [&](size_t k) {
    return (mesh.corner(k, 0).x() + mesh.corner(k, 1).x() + mesh.corner(k, 2).x()) / 3;
  };
  // The upper block's grains over x > 0 lifted 0.1 mm, the others in place: in contact where
  // the patch (1 mm) holds none of the lifted grains, out of contact where it holds only them.
  std::vector<WallGrain> upper = grains(Vec3::Zero(), [](const Vec3& p) { return p.x() < 0; });
  for (const WallGrain& g : grains(Vec3(0, 0, 0.1 * mm), [](const Vec3& p) { return p.x() > 0; }))
    upper.push_back(g);
  const ContactMap lifted = contact_map(teeth, lower, upper, {0, 0, 20 * mm, 8 * mm}, mapping);
  for (size_t k = 0; k < mesh.triangle_count(); ++k) {
    if (centroid_x(k) < -1 * mm) {
      EXPECT_EQ(lifted.state[k], 1) << k;
    } else if (centroid_x(k) > 1 * mm) {
      EXPECT_EQ(lifted.state[k], 0) << k;
    }
  }
  // Only the shared footprint counts: after 5 mm of shear, x from -5 to 10 mm.
  const PlanRectangle shared{2.5 * mm, 0, 15 * mm, 8 * mm};
  const ContactMap map = contact_map(teeth, lower, grains(Vec3::Zero()), shared, mapping);
  EXPECT_NEAR(map.area_shared, 0.75 * mesh.total_area(), 0.01 * mesh.total_area());
  for (size_t k = 0; k < mesh.triangle_count(); ++k)
    EXPECT_EQ(map.state[k] == -1, centroid_x(k) < -5 * mm) << k;
  // A triangle with no grain of the upper wall within its patch (the wall broke away there)
  // is out of contact.
  const std::vector<WallGrain> left = grains(Vec3::Zero(), [](const Vec3& p) { return p.x() < 0; });
  const ContactMap half = contact_map(teeth, lower, left, {0, 0, 20 * mm, 8 * mm}, mapping);
  for (size_t k = 0; k < mesh.triangle_count(); ++k)
    if (centroid_x(k) > 1 * mm) {
      EXPECT_EQ(half.state[k], 0) << k;
    }
  EXPECT_THROW(contact_map(teeth, lower, left, shared, {0, 1e-6}), std::invalid_argument);
  EXPECT_THROW(contact_map(teeth, lower, left, shared, {1 * mm, -1}), std::invalid_argument);
}

} // namespace
} // namespace rj
