// The 2-D grid locator against brute force over every triangle.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "surface/locator.hpp"
#include "surface/synthetic.hpp"

namespace {

constexpr double mm = 1e-3;

rj::TriangleMesh rough_patch() {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::fractal;
  s.length = 20 * mm;
  s.width = 12 * mm;
  s.resolution = 0.4 * mm;
  s.hurst = 0.6;
  s.rms = 0.8 * mm;
  s.seed = 5;
  return rj::make_synthetic_surface(s);
}

// Uppermost triangle containing (x, y) in plan, by testing them all.
std::optional<double> brute_height(const rj::TriangleMesh& m, double x, double y) {
  std::optional<double> best;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto &a = m.corner(t, 0), &b = m.corner(t, 1), &c = m.corner(t, 2);
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (det == 0) continue;
    const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    const double l0 = 1 - l1 - l2;
    if (l0 < -1e-10 || l1 < -1e-10 || l2 < -1e-10) continue;
    const double z = l0 * a.z() + l1 * b.z() + l2 * c.z();
    if (!best || z > *best) best = z;
  }
  return best;
}

TEST(SurfaceLocator, HeightMatchesBruteForceEverywhere) {
  const rj::TriangleMesh mesh = rough_patch();
  const rj::SurfaceLocator where(mesh);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(-11 * mm, 11 * mm), uy(-7 * mm, 7 * mm);
  int inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const auto fast = where.under(x, y);
    const auto slow = brute_height(mesh, x, y);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << x << " " << y;
    if (!fast) continue;
    ++inside;
    EXPECT_NEAR(fast->z, *slow, 1e-15);
    // The normal is the unit normal of the triangle found, pointing up.
    const auto& n = fast->normal;
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_GT(n.z(), 0);
    EXPECT_LT((n - mesh.unit_normal(fast->triangle)).norm(), 1e-12);
    EXPECT_NEAR(where.height_above({x, y, fast->z + 1e-4}), 1e-4, 1e-15);
  }
  EXPECT_GT(inside, 1500); // (20 × 12) / (22 × 14) of the samples fall on the surface
  EXPECT_TRUE(std::isnan(where.height_above({0.5, 0, 0})));
}

TEST(SurfaceLocator, VerticesAndEdgesAreFound) {
  const rj::TriangleMesh mesh = rough_patch();
  const rj::SurfaceLocator where(mesh);
  for (size_t v = 0; v < mesh.vertex_count(); v += 7) {
    const auto& p = mesh.vertices[v];
    const auto h = where.height(p.x(), p.y());
    ASSERT_TRUE(h) << v;
    EXPECT_NEAR(*h, p.z(), 1e-15);
  }
  // Midpoints of the grid's diagonals lie on edges shared by two triangles.
  for (size_t t = 0; t < mesh.triangle_count(); t += 11) {
    const Eigen::Vector3d mid = 0.5 * (mesh.corner(t, 0) + mesh.corner(t, 2));
    const auto h = where.height(mid.x(), mid.y());
    ASSERT_TRUE(h);
    EXPECT_NEAR(*h, mid.z(), 1e-15);
  }
}

// A hinted query answers what the grid answers, bit for bit, for points that wander over the
// surface from triangle to triangle, and for the surface's vertices and edges.
TEST(SurfaceLocator, HintedQueryGivesTheGridsAnswerBitForBit) {
  const rj::TriangleMesh mesh = rough_patch();
  const rj::SurfaceLocator where(mesh);
  EXPECT_FALSE(where.overlaps_in_plan());
  auto same = [&](double x, double y, uint32_t& hint) {
    const auto grid = where.under(x, y);
    const auto hinted = where.under(x, y, hint);
    ASSERT_EQ(grid.has_value(), hinted.has_value()) << x << " " << y;
    if (!grid) return;
    EXPECT_EQ(grid->triangle, hinted->triangle);
    EXPECT_EQ(std::bit_cast<uint64_t>(grid->z), std::bit_cast<uint64_t>(hinted->z));
    EXPECT_EQ(grid->normal, hinted->normal);
    EXPECT_EQ(hint, grid->triangle);
  };
  std::mt19937_64 rng(3);
  std::normal_distribution<double> step(0.0, 0.05 * mm);
  uint32_t hint = rj::SurfaceLocator::no_hint;
  double x = 0.0, y = 0.0;
  for (int k = 0; k < 20000; ++k) { // a walk of about 0.05 mm steps
    x = std::clamp(x + step(rng), -9.9 * mm, 9.9 * mm);
    y = std::clamp(y + step(rng), -5.9 * mm, 5.9 * mm);
    same(x, y, hint);
  }
  for (size_t v = 0; v < mesh.vertex_count(); v += 5)
    same(mesh.vertices[v].x(), mesh.vertices[v].y(), hint);
  for (size_t t = 0; t < mesh.triangle_count(); t += 7) {
    const Eigen::Vector3d mid = 0.5 * (mesh.corner(t, 0) + mesh.corner(t, 2));
    uint32_t from_t = static_cast<uint32_t>(t);
    same(mid.x(), mid.y(), from_t);
  }
}

// Where two triangles overlap in plan (a fold), the hint is not trusted: the uppermost answers.
TEST(SurfaceLocator, FoldedSurfaceIsSearchedWhateverTheHint) {
  rj::TriangleMesh fold;
  fold.vertices = {{0, 0, 0},   {1, 0, 0},   {0, 1, 0}, {0, 0, 0.5},
                   {1, 0, 0.5}, {0, 1, 0.5}, {2, 0, 0}, {2, 1, 0}};
  fold.triangles = {{0, 1, 2}, {3, 4, 5}, {1, 6, 7}};
  const rj::SurfaceLocator where(fold);
  EXPECT_TRUE(where.overlaps_in_plan());
  uint32_t hint = 0; // the lower of the two
  const auto hit = where.under(0.2, 0.2, hint);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->triangle, 1u);
  EXPECT_DOUBLE_EQ(hit->z, 0.5);
  // Triangles that share only an edge or a corner do not overlap.
  rj::TriangleMesh strip;
  strip.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.3}, {2, 0, 0.1}};
  strip.triangles = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}};
  EXPECT_FALSE(rj::SurfaceLocator(strip).overlaps_in_plan());
}

TEST(SurfaceLocator, SegmentCrossingMatchesBruteForce) {
  const rj::TriangleMesh mesh = rough_patch();
  const rj::SurfaceLocator where(mesh);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(-10 * mm, 10 * mm), uy(-6 * mm, 6 * mm),
      uz(-3 * mm, 3 * mm), step(-2 * mm, 2 * mm);
  int hits = 0, other_triangle = 0;
  for (int k = 0; k < 400; ++k) {
    // Short bonds and a few long oblique segments spanning many cells; every other one runs
    // from below the lowest point of the surface to above its highest, so it must cross.
    const double reach = k % 10 == 0 ? 8.0 : 1.0;
    Eigen::Vector3d a(ux(rng), uy(rng), uz(rng));
    Eigen::Vector3d b = a + reach * Eigen::Vector3d(step(rng), step(rng), step(rng));
    if (k % 2 == 1) {
      a.z() = -6 * mm;
      b.z() = 6 * mm;
      b.head<2>() = a.head<2>() + 0.25 * (b.head<2>() - a.head<2>());
    }
    std::optional<double> best;
    uint32_t best_t = 0;
    const Eigen::Vector3d d = b - a;
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
      const Eigen::Vector3d &p0 = mesh.corner(t, 0), e1 = mesh.corner(t, 1) - p0,
                            e2 = mesh.corner(t, 2) - p0;
      const Eigen::Matrix3d m = (Eigen::Matrix3d() << -d, e1, e2).finished();
      const Eigen::Vector3d sol =
          m.colPivHouseholderQr().solve(a - p0); // a + s d = p0 + u e1 + v e2
      if (sol(0) < 0 || sol(0) > 1 || sol(1) < 0 || sol(2) < 0 || sol(1) + sol(2) > 1) continue;
      if (!best || sol(0) < *best) best = sol(0), best_t = t;
    }
    const auto fast = where.crossing(a, b);
    ASSERT_EQ(fast.has_value(), best.has_value()) << k;
    if (!fast) continue;
    ++hits;
    EXPECT_NEAR(fast->t, *best, 1e-9);
    if (fast->triangle != best_t) ++other_triangle; // allowed only on a shared edge
    EXPECT_LT((fast->point - (a + fast->t * d)).norm(), 1e-15);
    EXPECT_GT(fast->normal.z(), 0);
  }
  EXPECT_GE(hits, 200); // the crossing half at least
  EXPECT_EQ(other_triangle, 0);
}

TEST(SurfaceLocator, VerticalSegmentHitsAtTheHeight) {
  const rj::TriangleMesh mesh = rough_patch();
  const rj::SurfaceLocator where(mesh);
  const double x = 1.234 * mm, y = -2.345 * mm;
  const auto cut = where.crossing({x, y, 5 * mm}, {x, y, -5 * mm});
  ASSERT_TRUE(cut);
  EXPECT_NEAR(cut->point.z(), *where.height(x, y), 1e-15);
  EXPECT_FALSE(where.crossing({x, y, 5 * mm}, {x, y, 4 * mm})); // above the surface
  EXPECT_FALSE(where.crossing({1, 1, 1}, {1, 1, -1}));          // beside it
}

} // namespace
