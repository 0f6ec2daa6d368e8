// Conditioning: levelling, centring, shear direction, crop, overhangs and mesh defects; where a
// surface with an irregular outline really covers the plan, and the crop to it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#include "surface/condition.hpp"
#include "surface/coverage.hpp"
#include "surface/overhang.hpp"
#include "surface/surface_job.hpp"
#include "surface/synthetic.hpp"
#include "surface/topology.hpp"

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180;
constexpr double mm = 1e-3;

rj::TriangleMesh fractal_patch() {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::fractal;
  s.length = 30 * mm;
  s.width = 20 * mm;
  s.resolution = 0.5 * mm;
  s.hurst = 0.7;
  s.rms = 0.5 * mm;
  s.seed = 11;
  return rj::make_synthetic_surface(s);
}

// Extrudes an (x, z) polyline along y over [0, width], like the synthetic profiles.
rj::TriangleMesh extrude(const std::vector<Eigen::Vector2d>& profile, double width, int rows) {
  rj::TriangleMesh m;
  for (const auto& p : profile)
    for (int j = 0; j <= rows; ++j) m.vertices.emplace_back(p.x(), width * j / rows, p.y());
  const auto ny = static_cast<uint32_t>(rows + 1);
  for (uint32_t i = 0; i + 1 < profile.size(); ++i)
    for (uint32_t j = 0; j + 1 < ny; ++j) {
      const uint32_t a = i * ny + j, b = (i + 1) * ny + j;
      m.triangles.push_back({a, b, b + 1});
      m.triangles.push_back({a, b + 1, a + 1});
    }
  return m;
}

TEST(SurfaceCondition, TiltRotationAndShiftAreUndone) {
  rj::TriangleMesh reference = fractal_patch();
  rj::level_surface(reference);
  const rj::SurfaceMetrics before = rj::measure_surface(reference, 0.5 * mm, 15 * deg);

  const Eigen::Matrix3d q = (Eigen::AngleAxisd(37 * deg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(28 * deg, Eigen::Vector3d(1, 2, 0.3).normalized()))
                                .toRotationMatrix();
  const Eigen::Vector3d shift(0.4, -1.3, 2.2);
  rj::TriangleMesh moved = reference;
  for (auto& p : moved.vertices) p = q * p + shift;

  // The reference's +x, seen from the moved file: its azimuth from the file's +x projected on
  // the mean plane, counter-clockwise about the plane's normal.
  const Eigen::Vector3d n = q * Eigen::Vector3d::UnitZ(), shear = q * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = (Eigen::Vector3d::UnitX() - n.x() * n).normalized();
  const double azimuth = std::atan2(u.cross(shear).dot(n), u.dot(shear));

  const rj::Leveling lv = rj::level_surface(moved, azimuth);
  EXPECT_NEAR(lv.tilt, std::acos(n.z()), 1e-9);
  EXPECT_LT((lv.transform.rotation * q - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  double worst = 0;
  for (size_t k = 0; k < moved.vertices.size(); ++k)
    worst = std::max(worst, (moved.vertices[k] - reference.vertices[k]).norm());
  EXPECT_LT(worst, 1e-12);
  // The transform maps the moved file onto the conditioned surface and its inverse back.
  const Eigen::Vector3d p = q * reference.vertices[123] + shift;
  EXPECT_LT((lv.transform.apply(p) - reference.vertices[123]).norm(), 1e-12);
  EXPECT_LT((lv.transform.inverse().apply(reference.vertices[123]) - p).norm(), 1e-12);

  const rj::SurfaceMetrics after = rj::measure_surface(moved, 0.5 * mm, 15 * deg);
  EXPECT_NEAR(after.profiles.z2_x, before.profiles.z2_x, 1e-9);
  EXPECT_NEAR(after.profiles.z2_y, before.profiles.z2_y, 1e-9);
  EXPECT_NEAR(after.profiles.rq_m, before.profiles.rq_m, 1e-12);
  EXPECT_NEAR(after.area_m2, before.area_m2, 1e-15);
  ASSERT_EQ(after.directional.size(), before.directional.size());
  for (size_t k = 0; k < after.directional.size(); ++k) {
    EXPECT_NEAR(after.directional[k].theta_max, before.directional[k].theta_max, 1e-9);
    EXPECT_NEAR(after.directional[k].a0, before.directional[k].a0, 1e-9);
  }
}

TEST(SurfaceCondition, MeanPlaneOfATiltedPlaneIsThePlane) {
  rj::TriangleMesh m = extrude({{0, 0}, {0.01, 0}, {0.03, 0}}, 0.02, 4);
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(30 * deg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto& p : m.vertices) p = tilt * p;
  const rj::MeanPlane plane = rj::fit_mean_plane(m);
  EXPECT_LT((plane.normal - tilt * Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((plane.centroid - tilt * Eigen::Vector3d(0.015, 0.01, 0)).norm(), 1e-12);
}

TEST(SurfaceCondition, ShearAzimuthTurnsTheSurface) {
  // A sawtooth whose ridges run along y: asking for the shear at 90° from the file's +x puts
  // the ridges along the new x, so the profiles along x become flat.
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = s.width = 40 * mm;
  s.resolution = 0.5 * mm;
  s.angle = 20 * deg;
  s.wavelength = 10 * mm;
  rj::TriangleMesh m = rj::make_synthetic_surface(s);
  rj::level_surface(m, 90 * deg);
  const rj::SurfaceMetrics metrics = rj::measure_surface(m, 0.5 * mm, 15 * deg);
  EXPECT_NEAR(metrics.profiles.z2_x, 0.0, 1e-9);
  EXPECT_NEAR(metrics.profiles.z2_y, std::tan(20 * deg), 1e-9);
}

TEST(SurfaceCondition, CropKeepsACentredRectangleExactly) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = 40 * mm;
  s.width = 20 * mm;
  s.resolution = 0.5 * mm;
  s.angle = 30 * deg;
  s.wavelength = 10 * mm;
  rj::TriangleMesh m = rj::make_synthetic_surface(s);
  rj::crop_to_rectangle(m, 30.3 * mm, 10.1 * mm); // cuts through triangles
  const rj::Bounds b = m.bounds();
  EXPECT_NEAR(b.min.x(), -15.15 * mm, 1e-15);
  EXPECT_NEAR(b.max.x(), 15.15 * mm, 1e-15);
  EXPECT_NEAR(b.min.y(), -5.05 * mm, 1e-15);
  EXPECT_NEAR(b.max.y(), 5.05 * mm, 1e-15);
  EXPECT_NEAR(m.total_area(), 30.3 * mm * 10.1 * mm / std::cos(30 * deg), 1e-13);
  // The cut vertices weld: a single piece without holes.
  rj::TriangleMesh copy = m;
  const rj::MeshDefects d = rj::repair_mesh(copy);
  EXPECT_EQ(d.pieces, 1u);
  EXPECT_EQ(d.holes, 0u);
  EXPECT_EQ(d.non_manifold_edges, 0u);
  EXPECT_THROW(rj::crop_to_rectangle(m, 50 * mm, 5 * mm), std::invalid_argument);
}

TEST(SurfaceCondition, SmallOverhangKeepsTheUpperEnvelope) {
  // A step whose riser leans back by 0.1 mm over 20 mm of plan: 0.5% overhangs.
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= 100; ++k) profile.emplace_back(0.1e-3 * k, 0.0);
  profile.emplace_back(9.9e-3, 1e-3);
  for (int k = 0; k <= 101; ++k) profile.emplace_back(10e-3 + 0.1e-3 * k, 1e-3);
  rj::TriangleMesh m = extrude(profile, 10e-3, 10);
  const rj::Overhang o = rj::keep_upper_envelope(m, 0.01);
  EXPECT_NEAR(o.area_m2, 0.1e-3 * 10e-3, 1e-15);
  EXPECT_NEAR(o.plan_area_m2, 20.1e-3 * 10e-3, 1e-13);
  EXPECT_NEAR(o.fraction, 0.1 / 20.1, 1e-12);
  EXPECT_EQ(o.triangles, 20u);      // the leaning riser
  EXPECT_EQ(o.hidden_removed, 20u); // the lower floor under the overhang (x in 9.9–10 mm)
  EXPECT_NEAR(rj::measure_overhang(m).area_m2, 0.0, 1e-18);
  EXPECT_NEAR(m.projected_area(), 20.1e-3 * 10e-3, 1e-13);
}

TEST(SurfaceCondition, LargeOverhangIsRefusedWithItsShare) {
  std::vector<Eigen::Vector2d> profile{{0, 0}, {10e-3, 0}, {9e-3, 1e-3}, {20e-3, 1e-3}};
  rj::TriangleMesh m = extrude(profile, 10e-3, 2);
  try {
    rj::keep_upper_envelope(m, 0.01);
    FAIL() << "a 5% overhang must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overhangs over 5%"), std::string::npos) << e.what();
  }
}

TEST(SurfaceCondition, InconsistentWindingIsMadeConsistent) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = s.width = 20 * mm;
  s.resolution = 0.5 * mm;
  s.angle = 25 * deg;
  s.wavelength = 5 * mm;
  const rj::TriangleMesh good = rj::make_synthetic_surface(s);
  rj::TriangleMesh mixed = good;
  // Every third triangle wound the other way, triangle 0 kept.
  for (size_t t = 1; t < mixed.triangle_count(); t += 3)
    std::swap(mixed.triangles[t][1], mixed.triangles[t][2]);
  const rj::MeshDefects d = rj::repair_mesh(mixed);
  EXPECT_EQ(d.turned, (good.triangle_count() + 1) / 3);
  ASSERT_EQ(mixed.triangle_count(), good.triangle_count());
  for (size_t t = 0; t < good.triangle_count(); ++t)
    EXPECT_LT((mixed.unit_normal(t) - good.unit_normal(t)).norm(), 1e-12) << t;
  // Without the repair, a third of the surface would face down: a 33% "overhang".
  rj::TriangleMesh copy = good;
  EXPECT_EQ(rj::repair_mesh(copy).turned, 0u);
}

TEST(SurfaceCondition, RepairCountsAndRemovesDefects) {
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= 4; ++k) profile.emplace_back(k * 1e-3, 0.0);
  const rj::TriangleMesh grid = extrude(profile, 4e-3, 4); // 4 × 4 squares, 32 triangles
  rj::TriangleMesh m = grid;
  // A hole: drop the two triangles of an interior square (square i = 1, j = 1).
  m.triangles.erase(m.triangles.begin() + 10, m.triangles.begin() + 12);
  m.triangles.push_back(m.triangles[0]);                                            // duplicate
  m.triangles.push_back({m.triangles[0][1], m.triangles[0][0], m.triangles[0][2]}); // reversed
  m.triangles.push_back({0, 1, 2}); // collinear corners (x = 0, y = 0, 1, 2 mm): zero area
  m.triangles.push_back({3, 3, 4}); // repeated corner
  rj::MeshDefects d = rj::repair_mesh(m);
  EXPECT_EQ(d.duplicate_removed, 2u);
  EXPECT_EQ(d.degenerate_removed, 2u);
  EXPECT_EQ(d.non_manifold_edges, 0u);
  EXPECT_EQ(d.holes, 1u);
  EXPECT_EQ(d.pieces, 1u);
  EXPECT_EQ(m.triangle_count(), 30u);

  // A fin standing on the interior diagonal (0,0)-(1,1) mm makes that edge non-manifold.
  m = grid;
  m.vertices.emplace_back(0.5e-3, 0.5e-3, 1e-3);
  m.triangles.push_back({0, 6, static_cast<uint32_t>(m.vertices.size() - 1)});
  d = rj::repair_mesh(m);
  EXPECT_EQ(d.non_manifold_edges, 1u);
  EXPECT_EQ(d.holes, 0u); // the fin's free edges are an open chain, not a loop
  EXPECT_EQ(d.duplicate_removed + d.degenerate_removed, 0u);
}

} // namespace

namespace {

// A 20 x 28 mm grid surface at 0.5 mm, its quadrant x > 0, y > 6 mm cut away (an L-shaped
// outline, as a scan with a missing corner).
rj::TriangleMesh cut_corner_surface() {
  rj::TriangleMesh m;
  const int nx = 40, ny = 56;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = -10 * mm + 0.5 * mm * i, y = -14 * mm + 0.5 * mm * j;
      m.vertices.emplace_back(x, y, 0.2 * mm * std::sin(x / mm) * std::cos(0.7 * y / mm));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i >= 20 && j >= 40) continue; // x > 0, y > 6 mm
      const auto a = static_cast<uint32_t>(j * (nx + 1) + i), c = a + nx + 1;
      m.triangles.push_back({a, a + 1, c + 1});
      m.triangles.push_back({a, c + 1, c});
    }
  return m;
}

} // namespace

TEST(SurfaceCoverage, LargestRectangleOfAnLShapedScan) {
  // Covered: all of y <= 6 mm (20 x 20 mm, 400 mm2), and x <= 0 above (10 x 28 mm, 280 mm2):
  // the largest rectangle is the lower 20 x 20 mm, centred at (0, -4) mm.
  const rj::TriangleMesh m = cut_corner_surface();
  const rj::PlanRectangle r = rj::largest_covered_rectangle(m, 0.25 * mm); // on the 6 mm edge
  EXPECT_NEAR(r.length, 20 * mm, 1e-12);
  EXPECT_NEAR(r.width, 20 * mm, 1e-12);
  EXPECT_NEAR(r.centre_x, 0, 1e-12);
  EXPECT_NEAR(r.centre_y, -4 * mm, 1e-12);
  // On a grid that misses the edge, the rectangle is found to within a cell.
  const double cell = rj::coverage_cell(m);
  const rj::PlanRectangle g = rj::largest_covered_rectangle(m, cell);
  EXPECT_NEAR(g.length, 20 * mm, cell);
  EXPECT_LE(g.width, 20 * mm);
  EXPECT_GE(g.width, 20 * mm - cell);
  EXPECT_NEAR(g.centre_y, -4 * mm, cell);
  // Cut away x > 0, y < -6 mm as well: the tall left half (10 x 28 mm, 280 mm2) beats the band
  // across (20 x 12 mm).
  rj::TriangleMesh narrow = m;
  std::erase_if(narrow.triangles, [&](const auto& t) {
    const Eigen::Vector3d c =
        (narrow.vertices[t[0]] + narrow.vertices[t[1]] + narrow.vertices[t[2]]) / 3;
    return c.x() > 0 && c.y() < -6 * mm;
  });
  const rj::PlanRectangle t = rj::largest_covered_rectangle(narrow, 0.25 * mm);
  EXPECT_NEAR(t.length, 10 * mm, 1e-12);
  EXPECT_NEAR(t.width, 28 * mm, 1e-12);
  EXPECT_NEAR(t.centre_x, -5 * mm, 1e-12);
  // The missing corner is found inside a box that reaches into it, and not inside one that
  // stays clear of it.
  const auto gap = rj::uncovered_point(m, {0, 0, 16 * mm, 16 * mm}, 0.25 * mm);
  ASSERT_TRUE(gap);
  EXPECT_GT(gap->x(), 0);
  EXPECT_GT(gap->y(), 6 * mm);
  EXPECT_FALSE(rj::uncovered_point(m, {0, -4 * mm, 20 * mm, 20 * mm}, 0.25 * mm));
  EXPECT_THROW(rj::largest_covered_rectangle(m, 0), std::invalid_argument);
}

TEST(SurfaceCoverage, CropToAnOffCentreRectangleAndCropMax) {
  rj::TriangleMesh m = cut_corner_surface();
  const double area = m.total_area();
  rj::TriangleMesh crop = m;
  rj::crop_to_rectangle(crop, rj::PlanRectangle{-2.6 * mm, -4.1 * mm, 12.3 * mm, 15.1 * mm});
  const rj::Bounds b = crop.bounds();
  EXPECT_NEAR(b.min.x(), -8.75 * mm, 1e-15);
  EXPECT_NEAR(b.max.x(), 3.55 * mm, 1e-15);
  EXPECT_NEAR(b.min.y(), -11.65 * mm, 1e-15);
  EXPECT_NEAR(b.max.y(), 3.45 * mm, 1e-15);
  EXPECT_LT(crop.total_area(), area);
  EXPECT_THROW(rj::crop_to_rectangle(crop, rj::PlanRectangle{5 * mm, 0, 12.3 * mm, 5 * mm}),
               std::invalid_argument); // reaches past x = 3.55 mm

  // The job's --crop max: the lower 20 x 20 mm square, moved to the origin, all of it covered.
  rj::SurfaceJob job;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("rj_cut_" + std::to_string(::getpid()) + ".obj");
  {
    std::ofstream obj(file);
    obj.precision(17);
    for (const auto& v : m.vertices) obj << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles)
      obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  job.input = file;
  job.scale = 1.0;
  job.crop_max = true;
  const rj::SurfaceResult r = rj::run_surface_job(job, [](const std::string&) {});
  std::filesystem::remove(file);
  ASSERT_TRUE(r.crop);
  // Levelling tilts the surface a little, so the square is found within a cell of 20 mm.
  EXPECT_NEAR(r.crop->length, 20 * mm, 2 * rj::coverage_cell(m));
  EXPECT_NEAR(r.crop->width, 20 * mm, 2 * rj::coverage_cell(m));
  const rj::Bounds c = r.mesh.bounds();
  EXPECT_NEAR(c.min.x(), -c.max.x(), 1e-12);
  EXPECT_NEAR(c.min.y(), -c.max.y(), 1e-12);
  EXPECT_NEAR(r.covered.length, r.crop->length, 1e-9);
  EXPECT_NEAR(r.covered.width, r.crop->width, 1e-9);
  EXPECT_FALSE(rj::uncovered_point(r.mesh, {0, 0, r.crop->length, r.crop->width}, 0.1 * mm));
  EXPECT_EQ(r.report["crop"]["max"], true);
  EXPECT_NEAR(r.report["largest_rectangle"]["size_m"][0].get<double>(), r.crop->length, 1e-12);
}
