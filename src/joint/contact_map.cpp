#include "joint/contact_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "joint/joint_surface.hpp"

namespace rj {

namespace {

// The points in plan, bucketed on a square grid: the nearest to a query is among the cells
// within reach of it.
class PlanGrid {
public:
  PlanGrid(const std::vector<Vec3>& points, double cell) : points_(points), cell_(cell) {
    if (points.empty()) return;
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    double x1 = -x0_, y1 = -y0_;
    for (const Vec3& p : points) {
      x0_ = std::min(x0_, p.x()), y0_ = std::min(y0_, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
    nx_ = static_cast<long>((x1 - x0_) / cell_) + 1;
    ny_ = static_cast<long>((y1 - y0_) / cell_) + 1;
    start_.assign(static_cast<size_t>(nx_ * ny_) + 1, 0);
    for (const Vec3& p : points) ++start_[index(p.x(), p.y()) + 1];
    for (size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
    items_.resize(points.size());
    std::vector<size_t> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < points.size(); ++k)
      items_[fill[index(points[k].x(), points[k].y())]++] = k;
  }

  // The nearest point within reach (plan distance; ties to the lower index), or -1.
  long nearest(double x, double y, double reach) const {
    if (points_.empty()) return -1;
    const long span = static_cast<long>(std::ceil(reach / cell_));
    const long cx = static_cast<long>(std::floor((x - x0_) / cell_));
    const long cy = static_cast<long>(std::floor((y - y0_) / cell_));
    long best = -1;
    double best_d2 = reach * reach;
    for (long j = std::max(0L, cy - span); j <= std::min(ny_ - 1, cy + span); ++j)
      for (long i = std::max(0L, cx - span); i <= std::min(nx_ - 1, cx + span); ++i) {
        const size_t c = static_cast<size_t>(j * nx_ + i);
        for (size_t k = start_[c]; k < start_[c + 1]; ++k) {
          const Vec3& p = points_[items_[k]];
          const double d2 = (p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y);
          const long idx = static_cast<long>(items_[k]);
          if (d2 < best_d2 || (d2 == best_d2 && best >= 0 && idx < best)) best = idx, best_d2 = d2;
        }
      }
    return best;
  }

private:
  size_t index(double x, double y) const {
    const long i = std::clamp(static_cast<long>((x - x0_) / cell_), 0L, nx_ - 1);
    const long j = std::clamp(static_cast<long>((y - y0_) / cell_), 0L, ny_ - 1);
    return static_cast<size_t>(j * nx_ + i);
  }
  const std::vector<Vec3>& points_;
  double cell_;
  double x0_ = 0, y0_ = 0;
  long nx_ = 0, ny_ = 0;
  std::vector<size_t> start_, items_;
};

const Wall* find_wall(const Model& m, const char* name) {
  for (const Wall& w : m.walls)
    if (w.name == name) return &w;
  return nullptr;
}

} // namespace

ContactMap contact_map(const TriangleMesh& surface, const std::vector<Vec3>& points,
                       const std::vector<char>& touching, const PlanRectangle& shared,
                       double reach) {
  if (points.size() != touching.size())
    throw std::invalid_argument("contact map: one contact state per point needed");
  if (!(reach > 0)) throw std::invalid_argument("contact map: the reach must be positive");
  ContactMap map;
  map.state.assign(surface.triangle_count(), -1);
  const PlanGrid grid(points, reach / 2);
  const double x0 = shared.centre_x - shared.length / 2, x1 = shared.centre_x + shared.length / 2;
  const double y0 = shared.centre_y - shared.width / 2, y1 = shared.centre_y + shared.width / 2;
  for (size_t t = 0; t < surface.triangle_count(); ++t) {
    const Vec3 c = (surface.corner(t, 0) + surface.corner(t, 1) + surface.corner(t, 2)) / 3.0;
    if (c.x() < x0 || c.x() > x1 || c.y() < y0 || c.y() > y1) continue;
    const long k = grid.nearest(c.x(), c.y(), reach);
    const bool in = k >= 0 && touching[static_cast<size_t>(k)];
    map.state[t] = in ? 1 : 0;
    const double a = surface.area(t);
    map.area_shared += a;
    if (in) map.area_in_contact += a;
  }
  return map;
}

ContactMap joint_contact_map(const Model& m) {
  if (!m.joint) return {};
  const Particles& p = m.particles;
  std::vector<Vec3> points;
  std::vector<char> touching;
  points.reserve(m.smooth_joints.size());
  touching.reserve(m.smooth_joints.size());
  for (const SmoothJoint& j : m.smooth_joints) {
    points.push_back(0.5 * (p.x[j.i] + p.x[j.j]));
    // The walls' own overlap, not the force: a joint whose spheres do not touch yet carries
    // no force (its area ramps up with the spheres' overlap) while its walls already press.
    touching.push_back(j.state == JointState::bonded || j.overlap > 0.0);
  }
  const Bounds b = m.joint->mesh.bounds();
  PlanRectangle shared{0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), b.extent().x(),
                       b.extent().y()};
  const Wall *lx0 = find_wall(m, "lower x-"), *lx1 = find_wall(m, "lower x+");
  const Wall *ux0 = find_wall(m, "upper x-"), *ux1 = find_wall(m, "upper x+");
  const Wall *ly0 = find_wall(m, "lower y-"), *ly1 = find_wall(m, "lower y+");
  if (lx0 && lx1 && ux0 && ux1 && ly0 && ly1) {
    const double x0 = std::max(lx0->point.x(), ux0->point.x());
    const double x1 = std::min(lx1->point.x(), ux1->point.x());
    const double y0 = ly0->point.y(), y1 = ly1->point.y();
    shared = {0.5 * (x0 + x1), 0.5 * (y0 + y1), std::max(0.0, x1 - x0), y1 - y0};
  }
  double rmax = 0;
  for (double r : p.r) rmax = std::max(rmax, r);
  return contact_map(m.joint->mesh, points, touching, shared, rmax > 0 ? 2 * rmax : 1e-3);
}

} // namespace rj
