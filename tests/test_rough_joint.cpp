// Rough joints sheared past their apexes, against the closed form of rigid mated walls (the
// platen's rise, an instrument the joint's law does not set): a saw-tooth over a whole
// wavelength rides up and down its teeth and slides down the lee faces at tan(phi - i), a
// sinusoid rises as 2a sin(pi ds / L), a self-affine surface as max[z(x) - z(x - ds)]; CNS
// follows the geometry; a joint's own dilation angle persists over many diameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "joint/contact_map.hpp"
#include "joint/joint_surface.hpp"
#include "shear_fixtures.hpp"
#include "surface/mated_walls.hpp"

namespace rj {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
using test::Result;
using test::row_at;
using test::shear;

test::JointedBox long_sawtooth_box() {
  return {"saw15-24x8x10", Vec3(0.024, 0.008, 0.010), 4e-4,
          test::sawtooth_surface(0.032, 0.012, 15.0, 0.008), false};
}

Model unbreakable(const test::JointedBox& box) {
  Model m = load_model(test::jointed_box(box));
  test::make_bonds_unbreakable(m);
  return m;
}

TEST(MatedWalls, SawToothAndSinusoidGiveTheirClosedForms) {
  SyntheticSpec saw = test::sawtooth_surface(0.032, 0.012, 15.0, 0.008);
  const TriangleMesh teeth = make_synthetic_surface(saw);
  const SurfaceLocator on_teeth(teeth);
  const PlanRect plan{-0.012, 0.012, -0.004, 0.004};
  for (double ds : {0.5e-3, 2e-3, 4e-3, 6e-3, 7.5e-3}) {
    const double expected = std::tan(saw.angle) * std::min(ds, saw.wavelength - ds);
    EXPECT_NEAR(rigid_mated_dilation(on_teeth, plan, ds, 1e-3), expected, 1e-9) << ds;
  }
  SyntheticSpec sine;
  sine.kind = SyntheticKind::sinusoid;
  sine.length = 0.032;
  sine.width = 0.012;
  sine.resolution = 1e-4;
  sine.amplitude = 5e-4;
  sine.wavelength = 0.008;
  const TriangleMesh waves = make_synthetic_surface(sine);
  const SurfaceLocator on_waves(waves);
  for (double ds : {1e-3, 2e-3, 4e-3}) {
    const double expected = 2.0 * sine.amplitude * std::sin(std::numbers::pi * ds / 0.008);
    // The mesh's chords lie within a (pi res / L)^2 / 2 of the sine's amplitude.
    EXPECT_NEAR(rigid_mated_dilation(on_waves, plan, ds, 1e-4), expected, 2e-3 * expected) << ds;
  }
  EXPECT_THROW(rigid_mated_dilation(on_teeth, plan, 0.03, 1e-3), std::invalid_argument);
}

TEST(RoughJoint, SawToothRidesUpAndDownItsTeethOverAWholeWavelength) {
  Model m = unbreakable(long_sawtooth_box());
  const double phi = std::atan(m.material.smooth_joint.friction), i = 15.0 * deg, L = 0.008;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = L;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 160;
  // The dilation against the geometry, not the peak: this pace (four times the default) is
  // no quasi-static peak, and the check's restarts would only slow the test.
  spec.inertia_bound = 0.0;
  const Result r = shear(std::move(m), spec);
  auto rigid = [&](double ds) { return std::tan(i) * std::min(ds, L - ds); };
  for (double f : {0.25, 0.5, 0.75}) {
    const ShearRow& row = row_at(r.rows, f * L);
    RecordProperty("dilation_at_" + std::to_string(f), std::to_string(row.normal_displacement));
    EXPECT_NEAR(row.normal_displacement, rigid(row.shear_displacement),
                0.1 * rigid(row.shear_displacement))
        << "at ds " << row.shear_displacement;
  }
  // On the descent the block slides down the lee faces: tau / sigma_n = tan(phi - i).
  const double down = std::tan(phi - i);
  int n = 0;
  for (const ShearRow& row : r.rows) {
    if (row.shear_displacement < 0.6 * L || row.shear_displacement > 0.9 * L) continue;
    EXPECT_NEAR(row.shear_stress / row.normal_stress, down, 0.1 * down)
        << "at ds " << row.shear_displacement;
    ++n;
  }
  EXPECT_GT(n, 30);
  // Back in the next valley the joint has closed again.
  EXPECT_LT(std::abs(r.rows.back().normal_displacement), 0.05 * rigid(0.5 * L));
  // The contact map follows rigid walls: the upper block's faces lie on the lower's over the
  // faces that face the shear, from ds past each valley to the ridge, on the way up, then over
  // the lee faces on the way down; the rest of the walls have parted. Rigid walls here: the
  // same map with every grain of the upper block moved by (ds, 0, rise). The map is made of
  // whole triangles, so where the contact's edge crosses a triangle's centroid a whole column
  // of them changes at once: the edge is checked to lie within 50 um of the rigid walls' at the
  // box's displacement, the ratio between the rigid walls' ratios 50 um either side (measured:
  // up to 28 um, on the way down; the row's displacement is the box's, not the block's).
  const JointSurface& teeth = *r.model.joint;
  const Bounds plan = teeth.mesh.bounds(); // the box's frame: the surface centred on it
  const double cx = 0.5 * (plan.min.x() + plan.max.x()), cy = 0.5 * (plan.min.y() + plan.max.y());
  std::vector<WallGrain> lower;
  for (double y = plan.min.y(); y <= plan.max.y(); y += 2e-4)
    for (double x = plan.min.x(); x <= plan.max.x(); x += 2e-4)
      lower.push_back({Vec3(x, y, 0), Vec3::Zero()});
  auto rigid_walls = [&](double ds) {
    const Vec3 u(ds, 0, rigid(ds));
    std::vector<WallGrain> upper;
    for (const WallGrain& g : lower) upper.push_back({g.position + u, u});
    return contact_map(teeth, lower, upper, {cx + 0.5 * ds, cy, 0.024 - ds, 0.008}, {4e-4, 1e-6})
        .ratio();
  };
  int mapped = 0;
  for (const ShearRow& row : r.rows) {
    const double ds = row.shear_displacement, f = ds / L;
    if (f < 0.05 || (f > 0.45 && f < 0.55) || f > 0.95) continue;
    const double a = rigid_walls(ds - 5e-5), b = rigid_walls(ds + 5e-5);
    EXPECT_GE(row.contact_area_ratio, std::min(a, b) - 0.03) << "at ds " << ds;
    EXPECT_LE(row.contact_area_ratio, std::max(a, b) + 0.03) << "at ds " << ds;
    ++mapped;
  }
  EXPECT_GT(mapped, 100);
}

TEST(RoughJoint, SinusoidRisesAsTwiceItsAmplitudeTimesTheSineOfPiDsOverTheWavelength) {
  test::JointedBox box{"sine0.5-16x8x10", Vec3(0.016, 0.008, 0.010), 4e-4, {}, false};
  box.surface.kind = SyntheticKind::sinusoid;
  box.surface.length = 0.024;
  box.surface.width = 0.012;
  box.surface.resolution = 2.5e-4;
  box.surface.amplitude = 5e-4;
  box.surface.wavelength = 0.008;
  Model m = unbreakable(box);
  const double a = box.surface.amplitude, L = box.surface.wavelength;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 0.5 * L;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 80;
  // The dilation against the geometry, not the peak: this pace (four times the default) is
  // no quasi-static peak, and the check's restarts would only slow the test.
  spec.inertia_bound = 0.0;
  const Result r = shear(std::move(m), spec);
  for (double f : {0.25, 0.5}) {
    const ShearRow& row = row_at(r.rows, f * L);
    const double rigid = 2.0 * a * std::sin(std::numbers::pi * row.shear_displacement / L);
    RecordProperty("dilation_at_" + std::to_string(f), std::to_string(row.normal_displacement));
    EXPECT_NEAR(row.normal_displacement, rigid, 0.1 * rigid) << "at ds " << row.shear_displacement;
  }
}

// CNS: the normal stress follows the stiffness times the teeth's geometry, tan(i) ds, not the
// servo's own reading of the platen, up to the apexes, from the joint's forces and from the
// platen. At the default shear velocity: near the apexes the faces still in contact are
// narrower than a grain and a few contacts carry the block, which bounces on them if sheared
// faster (measured at 4x the default, the joint's row means swing 9% and the platen's 2.3%
// beyond 0.375 of the wavelength; at the default 1.7% and 0.8%).
TEST(RoughJoint, ConstantNormalStiffnessFollowsTheTeethsGeometry) {
  Model m = unbreakable({"saw15-16x8x10", Vec3(0.016, 0.008, 0.010), 4e-4,
                         test::sawtooth_surface(0.024, 0.012, 15.0, 0.008), false});
  const double i = 15.0 * deg, L = 0.008;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.normal_stiffness = 1e9; // Pa/m: sigma_n doubles over half a wavelength
  spec.shear_displacement = 0.5 * L;
  spec.rows = 80;
  const Result r = shear(std::move(m), spec);
  int n = 0;
  for (const ShearRow& row : r.rows) {
    if (row.shear_displacement < 0.1 * L) continue;
    const double expected =
        spec.normal_stress + spec.normal_stiffness * std::tan(i) * row.shear_displacement;
    EXPECT_NEAR(row.normal_stress, expected, 0.03 * expected) << "at ds " << row.shear_displacement;
    EXPECT_NEAR(row.platen_normal_stress, expected, 0.03 * expected)
        << "at ds " << row.shear_displacement;
    ++n;
  }
  EXPECT_GE(n, 63); // every row from 0.1 of the wavelength
  EXPECT_GT(r.rows.back().shear_displacement, 0.49 * L);
}

// A planar joint with a dilation angle: the block rises at tan(psi), through the contacts that
// are made and lost as it slides ten diameters, to an opening (1.9 mm) far wider than the
// spheres across it could bridge by touching.
TEST(RoughJoint, PlanarJointWithADilationAngleRisesAtTanPsiOverTenDiameters) {
  Model m = unbreakable({"planar-24x6x6", Vec3(0.024, 0.006, 0.006), 4e-4,
                         test::planar_surface(0.030, 0.010), false});
  const double psi = 10.0 * deg;
  m.material.smooth_joint.dilation_angle = psi;
  const double d = test::mean_diameter(m);
  DirectShear spec;
  spec.normal_stress = 2e6;
  spec.shear_displacement = 10.0 * d;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 100;
  const Result r = shear(std::move(m), spec);
  int n = 0;
  for (const ShearRow& row : r.rows) {
    if (row.shear_displacement < d) continue;
    const double expected = std::tan(psi) * row.shear_displacement;
    EXPECT_NEAR(row.normal_displacement, expected, 0.05 * expected)
        << "at ds " << row.shear_displacement;
    ++n;
  }
  EXPECT_GT(n, 85);
}

// A self-affine surface made at 1 mm: the platen rises no higher than rigid mated walls would,
// and at least 0.8 as high, at two particle sizes, rmin 0.3 mm (a mean diameter of 0.8 mm,
// below the surface's resolution) and 0.4 mm (1.06 mm). Measured, at 0.5, 1 and 2 mm: 0.97,
// 0.88, 0.94 of them at rmin 0.3 mm; 0.99, 0.90, 0.86 at 0.4 mm (the walls act where grains
// across the joint are within reach, which samples them at the grain scale: docs/joint.md).
void dilates_as_rigid_mated_walls_at_most(double rmin) {
  char name[64];
  std::snprintf(name, sizeof name, "fractal1mm-16x8x10-r%.1f", rmin * 1e3);
  test::JointedBox box{name, Vec3(0.016, 0.008, 0.010), rmin, {}, false};
  box.surface.kind = SyntheticKind::fractal;
  box.surface.length = 0.024;
  box.surface.width = 0.012;
  box.surface.resolution = 1e-3;
  box.surface.hurst = 0.8;
  box.surface.rms = 3e-4;
  box.surface.seed = 3;
  Model m = unbreakable(box);
  // The plan area of the specimen, where the lower wall is.
  PlanRect plan{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (size_t k = 0; k < m.particles.size(); ++k) {
    plan.x0 = std::min(plan.x0, m.particles.x[k].x());
    plan.x1 = std::max(plan.x1, m.particles.x[k].x());
    plan.y0 = std::min(plan.y0, m.particles.x[k].y());
    plan.y1 = std::max(plan.y1, m.particles.x[k].y());
  }
  const std::shared_ptr<const JointSurface> surface = m.joint;
  DirectShear spec;
  spec.normal_stress = 0.5e6;
  spec.shear_displacement = 2e-3;
  spec.step_displacement = 2e-4 * rmin;
  spec.rows = 80;
  // The dilation against the geometry, not the peak: this pace (four times the default) is
  // no quasi-static peak, and the check's restarts would only slow the test.
  spec.inertia_bound = 0.0;
  const Result r = shear(std::move(m), spec);
  for (double ds : {0.5e-3, 1e-3, 2e-3}) {
    const ShearRow& row = row_at(r.rows, ds);
    const double rigid = rigid_mated_dilation(surface->locator, plan, row.shear_displacement, 1e-4);
    const double ratio = row.normal_displacement / rigid;
    std::printf("rmin %.1f mm, ds %.2f mm: platen rise %.4f mm, rigid mated walls %.4f mm, "
                "ratio %.3f\n",
                rmin * 1e3, row.shear_displacement * 1e3, row.normal_displacement * 1e3,
                rigid * 1e3, ratio);
    EXPECT_LE(ratio, 1.05) << "at ds " << row.shear_displacement;
    EXPECT_GE(ratio, 0.8) << "at ds " << row.shear_displacement;
  }
}

TEST(RoughJoint, SelfAffineSurfaceDilatesAsRigidMatedWallsWouldAtMostWithGrainsOfRmin03mm) {
  dilates_as_rigid_mated_walls_at_most(3e-4);
}

TEST(RoughJoint, SelfAffineSurfaceDilatesAsRigidMatedWallsWouldAtMostWithGrainsOfRmin04mm) {
  dilates_as_rigid_mated_walls_at_most(4e-4);
}

} // namespace
} // namespace rj
