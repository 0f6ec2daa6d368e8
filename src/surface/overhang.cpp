#include "surface/overhang.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "surface/locator.hpp"

namespace rj {
namespace {
// A triangle within this of vertical (|n.z| relative) is a cliff, not an overhang.
constexpr double vertical_slack = 1e-9;

bool faces_down(const TriangleMesh& mesh, size_t t) {
  const Eigen::Vector3d av = mesh.area_vector(t);
  return av.z() < -vertical_slack * av.norm();
}
} // namespace

Overhang measure_overhang(const TriangleMesh& mesh) {
  Overhang o;
  double signed_plan = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double z = mesh.area_vector(t).z();
    signed_plan += z;
    if (faces_down(mesh, t)) {
      o.area_m2 += -z;
      ++o.triangles;
    }
  }
  o.plan_area_m2 = signed_plan;
  o.fraction = signed_plan > 0 ? o.area_m2 / signed_plan : (o.area_m2 > 0 ? 1.0 : 0.0);
  return o;
}

Overhang keep_upper_envelope(TriangleMesh& mesh, double max_fraction) {
  Overhang o = measure_overhang(mesh);
  if (o.fraction > max_fraction) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "the surface overhangs over " << 100 * o.fraction << "% of its area (" << o.triangles
        << " downward-facing triangles; at most " << 100 * max_fraction
        << "% allowed): it is not a height field over its mean plane";
    throw std::invalid_argument(msg.str());
  }
  if (o.triangles == 0) return o;
  TriangleMesh upward;
  upward.vertices = mesh.vertices;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!faces_down(mesh, t)) upward.triangles.push_back(mesh.triangles[t]);
  // The lower layer of a fold faces up too: drop the triangles whose centre lies beneath
  // another part of the surface.
  const double tol = 1e-9 * std::max(1e-12, upward.bounds().extent().norm());
  std::vector<std::array<uint32_t, 3>> kept;
  {
    const SurfaceLocator where(upward);
    for (size_t t = 0; t < upward.triangles.size(); ++t) {
      const Eigen::Vector3d c =
          (upward.corner(t, 0) + upward.corner(t, 1) + upward.corner(t, 2)) / 3.0;
      const auto top = where.height(c.x(), c.y());
      if (top && *top > c.z() + tol && upward.area_vector(t).z() > 0) {
        ++o.hidden_removed;
        continue;
      }
      kept.push_back(upward.triangles[t]);
    }
  }
  upward.triangles = std::move(kept);
  remove_unused_vertices(upward);
  mesh = std::move(upward);
  return o;
}

} // namespace rj
