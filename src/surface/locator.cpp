#include "surface/locator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace rj {
namespace {
// Relative slack on barycentric coordinates so that a point on an edge shared by two triangles
// is found in at least one of them despite rounding.
constexpr double edge_slack = 1e-10;
constexpr size_t max_cells_per_axis = 8192;
} // namespace

SurfaceLocator::SurfaceLocator(const TriangleMesh& mesh, double cells_per_triangle) : mesh_(mesh) {
  const Bounds b = mesh.bounds();
  const double lx = std::max(b.extent().x(), 0.0), ly = std::max(b.extent().y(), 0.0);
  const double span = std::max({lx, ly, 1e-12});
  const double target =
      std::max(1.0, cells_per_triangle * static_cast<double>(mesh.triangle_count()));
  const double area = std::max(lx * ly, span * span * 1e-6);
  cell_ = std::max(std::sqrt(area / target), span / static_cast<double>(max_cells_per_axis));
  // A small margin keeps points on the outer boundary inside the grid.
  const double margin = 1e-9 * span;
  x0_ = b.min.x() - margin;
  y0_ = b.min.y() - margin;
  nx_ = std::max<size_t>(1, static_cast<size_t>(std::ceil((lx + 2 * margin) / cell_)));
  ny_ = std::max<size_t>(1, static_cast<size_t>(std::ceil((ly + 2 * margin) / cell_)));

  plan_.reserve(mesh.triangle_count());
  for (uint32_t t = 0; t < static_cast<uint32_t>(mesh.triangle_count()); ++t) {
    const Eigen::Vector3d &a = mesh.corner(t, 0), &b = mesh.corner(t, 1), &c = mesh.corner(t, 2);
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    const double scale = (b - a).squaredNorm() + (c - a).squaredNorm();
    Eigen::Vector3d up = mesh.unit_normal(t);
    if (up.z() < 0) up = -up;
    plan_.push_back({a.x(), a.y(), a.z(), c.y() - a.y(), c.x() - a.x(), b.x() - a.x(),
                     b.y() - a.y(), b.z() - a.z(), c.z() - a.z(),
                     std::abs(det) <= 1e-14 * scale ? 0.0 : 1.0 / det, up});
  }

  const size_t cells = nx_ * ny_;
  std::vector<uint32_t> count(cells + 1, 0);
  auto cell_range = [&](uint32_t t, size_t& ix0, size_t& ix1, size_t& iy0, size_t& iy1) {
    const Eigen::Vector3d &p = mesh.corner(t, 0), &q = mesh.corner(t, 1), &r = mesh.corner(t, 2);
    ix0 = cell_x(std::min({p.x(), q.x(), r.x()}));
    ix1 = cell_x(std::max({p.x(), q.x(), r.x()}));
    iy0 = cell_y(std::min({p.y(), q.y(), r.y()}));
    iy1 = cell_y(std::max({p.y(), q.y(), r.y()}));
  };
  const auto n = static_cast<uint32_t>(mesh.triangle_count());
  for (uint32_t t = 0; t < n; ++t) {
    size_t ix0, ix1, iy0, iy1;
    cell_range(t, ix0, ix1, iy0, iy1);
    for (size_t iy = iy0; iy <= iy1; ++iy)
      for (size_t ix = ix0; ix <= ix1; ++ix) ++count[iy * nx_ + ix + 1];
  }
  for (size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  start_ = count;
  items_.resize(start_.back());
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  z_low_.assign(cells, std::numeric_limits<float>::infinity());
  z_high_.assign(cells, -std::numeric_limits<float>::infinity());
  for (uint32_t t = 0; t < n; ++t) {
    size_t ix0, ix1, iy0, iy1;
    cell_range(t, ix0, ix1, iy0, iy1);
    const double lo =
        std::min({mesh.corner(t, 0).z(), mesh.corner(t, 1).z(), mesh.corner(t, 2).z()});
    const double hi =
        std::max({mesh.corner(t, 0).z(), mesh.corner(t, 1).z(), mesh.corner(t, 2).z()});
    for (size_t iy = iy0; iy <= iy1; ++iy)
      for (size_t ix = ix0; ix <= ix1; ++ix) {
        const size_t c = iy * nx_ + ix;
        items_[fill[c]++] = t;
        // Rounded outwards to float, so the range always contains the triangles.
        z_low_[c] = std::min(z_low_[c], std::nextafter(static_cast<float>(lo), -INFINITY));
        z_high_[c] = std::max(z_high_[c], std::nextafter(static_cast<float>(hi), INFINITY));
      }
  }
  overlaps_in_plan_ = find_overlaps_in_plan();
}

// Separating axes of two triangles in plan: their interiors are disjoint when, along the normal
// of one of their six edges, their extents overlap by no more than a rounding's width
// (triangles that share an edge or a corner touch along such a normal).
bool SurfaceLocator::triangles_overlap_in_plan(uint32_t a, uint32_t b) const {
  const Eigen::Vector2d pa[3] = {mesh_.corner(a, 0).head<2>(), mesh_.corner(a, 1).head<2>(),
                                 mesh_.corner(a, 2).head<2>()};
  const Eigen::Vector2d pb[3] = {mesh_.corner(b, 0).head<2>(), mesh_.corner(b, 1).head<2>(),
                                 mesh_.corner(b, 2).head<2>()};
  double size = 0.0;
  for (int k = 0; k < 3; ++k)
    size = std::max({size, (pa[k] - pa[(k + 1) % 3]).norm(), (pb[k] - pb[(k + 1) % 3]).norm()});
  for (const Eigen::Vector2d* tri : {pa, pb})
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d edge = tri[(k + 1) % 3] - tri[k];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double lo_a = INFINITY, hi_a = -INFINITY, lo_b = INFINITY, hi_b = -INFINITY;
      for (int c = 0; c < 3; ++c) {
        lo_a = std::min(lo_a, axis.dot(pa[c])), hi_a = std::max(hi_a, axis.dot(pa[c]));
        lo_b = std::min(lo_b, axis.dot(pb[c])), hi_b = std::max(hi_b, axis.dot(pb[c]));
      }
      if (std::min(hi_a, hi_b) - std::max(lo_a, lo_b) <= 1e-9 * axis.norm() * size) return false;
    }
  return true;
}

// Every pair of triangles listed in one cell (any two that overlap share a cell).
bool SurfaceLocator::find_overlaps_in_plan() const {
  for (size_t c = 0; c + 1 < start_.size(); ++c)
    for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      if (plan_[items_[k]].inv_det == 0.0) continue;
      for (uint32_t l = k + 1; l < start_[c + 1]; ++l)
        if (plan_[items_[l]].inv_det != 0.0 && triangles_overlap_in_plan(items_[k], items_[l]))
          return true;
    }
  return false;
}

// Inlined into the queries: two per smooth joint and step, over about four candidates each.
[[gnu::always_inline]] inline bool SurfaceLocator::plan_contains(uint32_t t, double x, double y,
                                                                 double lowest, double& z) const {
  const PlanTriangle& p = plan_[t];
  if (p.inv_det == 0.0) return false;
  const double dx = x - p.ax, dy = y - p.ay;
  const double l1 = (dx * p.cy_ay - p.cx_ax * dy) * p.inv_det;
  const double l2 = (p.bx_ax * dy - dx * p.by_ay) * p.inv_det;
  const double l0 = 1.0 - l1 - l2;
  if (l0 < lowest || l1 < lowest || l2 < lowest) return false;
  z = p.az + l1 * p.bz_az + l2 * p.cz_az;
  return true;
}

Eigen::Vector3d SurfaceLocator::upward_normal(uint32_t t) const {
  return plan_[t].up;
}

std::optional<SurfaceLocator::PointHit> SurfaceLocator::under(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y) || items_.empty()) return std::nullopt;
  const double xe = x0_ + cell_ * static_cast<double>(nx_),
               ye = y0_ + cell_ * static_cast<double>(ny_);
  if (x < x0_ || y < y0_ || x > xe || y > ye) return std::nullopt;
  const size_t c = cell_y(y) * nx_ + cell_x(x);
  std::optional<PointHit> best;
  for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
    const uint32_t t = items_[k];
    double z;
    if (plan_contains(t, x, y, -edge_slack, z) && (!best || z > best->z))
      best = PointHit{t, z, Eigen::Vector3d::Zero()};
  }
  if (best) best->normal = upward_normal(best->triangle);
  return best;
}

std::optional<SurfaceLocator::PointHit> SurfaceLocator::under(double x, double y,
                                                              uint32_t& hint) const {
  // Well inside: every barycentric coordinate at least 1e-6 (the grid's test allows -1e-10).
  double z;
  if (!overlaps_in_plan_ && hint < plan_.size() && std::isfinite(x) && std::isfinite(y) &&
      plan_contains(hint, x, y, 1e-6, z))
    return PointHit{hint, z, plan_[hint].up};
  auto hit = under(x, y);
  if (hit) hint = hit->triangle;
  return hit;
}

std::optional<double> SurfaceLocator::height(double x, double y) const {
  if (auto hit = under(x, y)) return hit->z;
  return std::nullopt;
}

double SurfaceLocator::height_above(const Eigen::Vector3d& p) const {
  if (auto z = height(p.x(), p.y())) return p.z() - *z;
  return std::numeric_limits<double>::quiet_NaN();
}

bool SurfaceLocator::segment_hits(uint32_t t, const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                                  double& t_hit) const {
  // Möller–Trumbore, with the same edge slack as the plan test.
  const Eigen::Vector3d &p0 = mesh_.corner(t, 0), &p1 = mesh_.corner(t, 1),
                        &p2 = mesh_.corner(t, 2);
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm() * d.norm()) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = a - p0;
  const double u = s.dot(h) * inv;
  if (u < -edge_slack || u > 1 + edge_slack) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < -edge_slack || u + v > 1 + edge_slack) return false;
  const double tt = e2.dot(q) * inv;
  if (tt < 0 || tt > 1) return false;
  t_hit = tt;
  return true;
}

std::optional<SurfaceLocator::SegmentHit> SurfaceLocator::crossing(const Eigen::Vector3d& a,
                                                                   const Eigen::Vector3d& b) const {
  if (items_.empty() || !a.allFinite() || !b.allFinite()) return std::nullopt;
  const Eigen::Vector3d d = b - a;
  // Clip the segment's plan projection to the grid (slab method).
  const double xe = x0_ + cell_ * static_cast<double>(nx_),
               ye = y0_ + cell_ * static_cast<double>(ny_);
  double t0 = 0, t1 = 1;
  auto clip = [&](double origin, double dir, double lo, double hi) {
    if (dir == 0) return origin >= lo && origin <= hi;
    double ta = (lo - origin) / dir, tb = (hi - origin) / dir;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  if (!clip(a.x(), d.x(), x0_, xe) || !clip(a.y(), d.y(), y0_, ye)) return std::nullopt;

  // Walk the cells the projection passes through (Amanatides & Woo), stopping as soon as the
  // best crossing found lies before the exit of the current cell.
  const double sx = a.x() + t0 * d.x(), sy = a.y() + t0 * d.y();
  long ix = static_cast<long>(cell_x(sx)), iy = static_cast<long>(cell_y(sy));
  const double inf = std::numeric_limits<double>::infinity();
  const int step_x = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_y = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  auto boundary_t = [&](long i, int step, double origin, double dir, double base) {
    if (step == 0) return inf;
    const double edge = base + cell_ * static_cast<double>(step > 0 ? i + 1 : i);
    return (edge - origin) / dir;
  };
  double next_x = boundary_t(ix, step_x, a.x(), d.x(), x0_);
  double next_y = boundary_t(iy, step_y, a.y(), d.y(), y0_);
  const double delta_x = step_x ? cell_ / std::abs(d.x()) : inf;
  const double delta_y = step_y ? cell_ / std::abs(d.y()) : inf;

  std::optional<SegmentHit> best;
  double enter_t = t0;
  while (true) {
    const size_t c = static_cast<size_t>(iy) * nx_ + static_cast<size_t>(ix);
    const double leave_t = std::min({next_x, next_y, t1});
    const double za = a.z() + enter_t * d.z(), zb = a.z() + leave_t * d.z();
    const bool may_cross = std::min(za, zb) <= z_high_[c] && std::max(za, zb) >= z_low_[c];
    for (uint32_t k = may_cross ? start_[c] : start_[c + 1]; k < start_[c + 1]; ++k) {
      double th;
      if (segment_hits(items_[k], a, d, th) && (!best || th < best->t))
        best = SegmentHit{items_[k], th, {}, {}};
    }
    const double exit_t = std::min(next_x, next_y);
    if ((best && best->t <= exit_t) || exit_t > t1) break;
    enter_t = exit_t;
    if (next_x < next_y) {
      ix += step_x;
      next_x += delta_x;
    } else {
      iy += step_y;
      next_y += delta_y;
    }
    if (ix < 0 || iy < 0 || ix >= static_cast<long>(nx_) || iy >= static_cast<long>(ny_)) break;
  }
  if (best) {
    best->point = a + best->t * d;
    best->normal = upward_normal(best->triangle);
  }
  return best;
}

} // namespace rj
