#include "joint/contact_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "joint/joint_surface.hpp"

namespace rj {

namespace {

// The grains in plan, bucketed on a square grid: those within a radius of a point are among
// the cells that radius spans.
class PlanGrid {
public:
  PlanGrid(const std::vector<WallGrain>& grains, double cell) : grains_(grains), cell_(cell) {
    if (grains.empty()) return;
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    double x1 = -x0_, y1 = -y0_;
    for (const WallGrain& g : grains) {
      x0_ = std::min(x0_, g.position.x()), y0_ = std::min(y0_, g.position.y());
      x1 = std::max(x1, g.position.x()), y1 = std::max(y1, g.position.y());
    }
    nx_ = static_cast<long>((x1 - x0_) / cell_) + 1;
    ny_ = static_cast<long>((y1 - y0_) / cell_) + 1;
    start_.assign(static_cast<size_t>(nx_ * ny_) + 1, 0);
    for (const WallGrain& g : grains) ++start_[index(g.position) + 1];
    for (size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
    items_.resize(grains.size());
    std::vector<size_t> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < grains.size(); ++k) items_[fill[index(grains[k].position)]++] = k;
  }

  // The mean displacement of the grains within `radius` of (x, y) in plan, and how many there
  // are (summed in index order, so the mean does not depend on the grid).
  std::pair<Vec3, size_t> mean_displacement(double x, double y, double radius) const {
    if (grains_.empty()) return {Vec3::Zero(), 0};
    const long span = static_cast<long>(std::ceil(radius / cell_));
    const long cx = static_cast<long>(std::floor((x - x0_) / cell_));
    const long cy = static_cast<long>(std::floor((y - y0_) / cell_));
    found_.clear();
    for (long j = std::max(0L, cy - span); j <= std::min(ny_ - 1, cy + span); ++j)
      for (long i = std::max(0L, cx - span); i <= std::min(nx_ - 1, cx + span); ++i) {
        const size_t c = static_cast<size_t>(j * nx_ + i);
        for (size_t k = start_[c]; k < start_[c + 1]; ++k) {
          const Vec3& p = grains_[items_[k]].position;
          const double d2 = (p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y);
          if (d2 <= radius * radius) found_.push_back(items_[k]);
        }
      }
    std::sort(found_.begin(), found_.end());
    Vec3 sum = Vec3::Zero();
    for (size_t k : found_) sum += grains_[k].displacement;
    return {found_.empty() ? sum : sum / static_cast<double>(found_.size()), found_.size()};
  }

private:
  size_t index(const Vec3& p) const {
    const long i = std::clamp(static_cast<long>((p.x() - x0_) / cell_), 0L, nx_ - 1);
    const long j = std::clamp(static_cast<long>((p.y() - y0_) / cell_), 0L, ny_ - 1);
    return static_cast<size_t>(j * nx_ + i);
  }
  const std::vector<WallGrain>& grains_;
  double cell_;
  double x0_ = 0, y0_ = 0;
  long nx_ = 0, ny_ = 0;
  std::vector<size_t> start_, items_;
  mutable std::vector<size_t> found_;
};

const Wall* find_wall(const Model& m, const char* name) {
  for (const Wall& w : m.walls)
    if (w.name == name) return &w;
  return nullptr;
}

} // namespace

ContactMap contact_map(const JointSurface& surface, const std::vector<WallGrain>& lower,
                       const std::vector<WallGrain>& upper, const PlanRectangle& shared,
                       const ContactMapping& mapping) {
  if (!(mapping.patch_radius > 0))
    throw std::invalid_argument("contact map: the patch radius must be positive");
  if (!(mapping.tolerance >= 0))
    throw std::invalid_argument("contact map: the aperture tolerance must not be negative");
  const TriangleMesh& mesh = surface.mesh;
  ContactMap map;
  map.state.assign(mesh.triangle_count(), -1);
  const PlanGrid below(lower, mapping.patch_radius), above(upper, mapping.patch_radius);
  const double x0 = shared.centre_x - shared.length / 2, x1 = shared.centre_x + shared.length / 2;
  const double y0 = shared.centre_y - shared.width / 2, y1 = shared.centre_y + shared.width / 2;
  // The wall's height over c: the surface at insertion, moved by u (its point over c came from
  // c - u in plan).
  auto wall_height = [&](const Vec3& c, const Vec3& u) {
    return surface.at(Vec3(c.x() - u.x(), c.y() - u.y(), c.z())).z + u.z();
  };
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vec3 c = (mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2)) / 3.0;
    if (c.x() < x0 || c.x() > x1 || c.y() < y0 || c.y() > y1) continue;
    const auto [u_lo, n_lo] = below.mean_displacement(c.x(), c.y(), mapping.patch_radius);
    const auto [u_up, n_up] = above.mean_displacement(c.x(), c.y(), mapping.patch_radius);
    bool in = false;
    if (n_lo > 0 && n_up > 0) {
      const Vec3 a = mesh.area_vector(t);
      const double cos_dip = std::abs(a.z()) / a.norm();
      const double aperture = (wall_height(c, u_up) - wall_height(c, u_lo)) * cos_dip;
      in = aperture < mapping.tolerance; // NaN over a hole: out of contact
    }
    map.state[t] = in ? 1 : 0;
    const double area = mesh.area(t);
    map.area_shared += area;
    if (in) map.area_in_contact += area;
  }
  return map;
}

ContactMapping default_contact_mapping(const Model& m) {
  double rmax = 0, rsum = 0;
  for (double r : m.particles.r) rmax = std::max(rmax, r), rsum += r;
  const double rmean = m.particles.size() ? rsum / static_cast<double>(m.particles.size()) : 0;
  return {rmax > 0 ? 2 * rmax : 1e-3, rmean > 0 ? 0.01 * rmean : 1e-6};
}

ContactMap joint_contact_map(const Model& m) {
  if (!m.joint) return {};
  const Particles& p = m.particles;
  const ContactMapping mapping = default_contact_mapping(m);
  const double depth = 1.5 * mapping.patch_radius; // three largest radii
  std::vector<WallGrain> lower, upper;
  for (size_t k = 0; k < p.size(); ++k) {
    if (p.side[k] == 0 || (p.flags[k] & gouge) || p.joint_distance[k] > depth) continue;
    (p.side[k] < 0 ? lower : upper).push_back({p.x[k], p.x[k] - p.x0[k]});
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
  return contact_map(*m.joint, lower, upper, shared, mapping);
}

} // namespace rj
