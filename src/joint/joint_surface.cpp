#include "joint/joint_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rj {
namespace {
// Each smooth joint looks up two heights per step: a grid of 2 cells per triangle (instead of
// the locator's 0.5) lists about 4 candidates per cell instead of 8 on a regular
// triangulation, for about 50 bytes per triangle.
constexpr double cells_per_triangle = 2.0;
} // namespace

JointSurface::JointSurface(TriangleMesh placed)
    : mesh(std::move(placed)), locator(mesh, cells_per_triangle), bounds_(mesh.bounds()) {
  if (mesh.triangle_count() == 0) throw std::invalid_argument("the joint surface has no triangles");
}

Vec3 JointSurface::clamp_to_footprint(const Vec3& p) const {
  // A hair inside the edges, where the locator's point-in-triangle tests always answer.
  const Vec3 e = bounds_.extent();
  const double tx = 1e-9 * e.x(), ty = 1e-9 * e.y();
  return Vec3(std::clamp(p.x(), bounds_.min.x() + tx, bounds_.max.x() - tx),
              std::clamp(p.y(), bounds_.min.y() + ty, bounds_.max.y() - ty), p.z());
}

int JointSurface::side(const Vec3& p) const {
  const double h = locator.height_above(clamp_to_footprint(p));
  return h >= 0.0 ? 1 : -1;
}

double JointSurface::distance(const Vec3& p) const {
  const Vec3 q = clamp_to_footprint(p);
  const auto hit = locator.under(q.x(), q.y());
  if (!hit) throw std::runtime_error("the joint surface has a hole under a particle");
  // The vertical height times the normal's vertical part is the distance to the plane.
  return std::abs(q.z() - hit->z) * hit->normal.z();
}

JointSurface::Point JointSurface::at(const Vec3& p) const noexcept {
  const Vec3 q = clamp_to_footprint(p);
  const auto hit = locator.under(q.x(), q.y());
  if (!hit) return {std::numeric_limits<double>::quiet_NaN(), Vec3::UnitZ()};
  return {hit->z, hit->normal};
}

JointSurface::Point JointSurface::at(const Vec3& p, uint32_t& hint) const noexcept {
  const Vec3 q = clamp_to_footprint(p);
  const auto hit = locator.under(q.x(), q.y(), hint);
  if (!hit) return {std::numeric_limits<double>::quiet_NaN(), Vec3::UnitZ()};
  return {hit->z, hit->normal};
}

Vec3 JointSurface::normal_between(const Vec3& lower, const Vec3& upper) const {
  if (const auto cut = locator.crossing(lower, upper)) return cut->normal;
  const Vec3 mid = clamp_to_footprint(0.5 * (lower + upper));
  if (const auto hit = locator.under(mid.x(), mid.y())) return hit->normal;
  throw std::runtime_error("the joint surface has a hole between two particles");
}

} // namespace rj
