#include "procedure/insert_joint.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "detect/neighbor_pairs.hpp"
#include "joint/joint_surface.hpp"
#include "solve/neighbors.hpp"
#include "surface/coverage.hpp"

namespace rj {
namespace {

struct Extent {
  Vec3 lo, hi;
};

// The specimen's bounding box, particles' surfaces included.
Extent specimen_extent(const Model& m) {
  const Particles& p = m.particles;
  if (p.size() == 0) throw std::invalid_argument("the specimen has no particles");
  Extent e{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
  for (size_t k = 0; k < p.size(); ++k) {
    e.lo = e.lo.cwiseMin(p.x[k] - Vec3::Constant(p.r[k]));
    e.hi = e.hi.cwiseMax(p.x[k] + Vec3::Constant(p.r[k]));
  }
  return e;
}

// Mean height of the surface weighted by the triangles' areas in plan.
double mean_height(const TriangleMesh& s) {
  double sum = 0.0, area = 0.0;
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const double a = std::abs(s.area_vector(t).z());
    sum += a * (s.corner(t, 0).z() + s.corner(t, 1).z() + s.corner(t, 2).z()) / 3.0;
    area += a;
  }
  if (!(area > 0.0)) throw std::invalid_argument("the joint surface has no extent in plan");
  return sum / area;
}

std::string mm(double a, double b) {
  std::ostringstream o;
  o.precision(4);
  o << a * 1e3 << " x " << b * 1e3 << " mm";
  return o.str();
}

uint64_t id_key(uint32_t a, uint32_t b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

} // namespace

void require_coverage(const TriangleMesh& surface, const PlanRectangle& footprint, double spacing) {
  const double cell = coverage_cell(surface);
  const auto gap = uncovered_point(surface, footprint, std::min(cell, spacing));
  if (!gap) return;
  const PlanRectangle r = largest_covered_rectangle(surface, cell);
  std::ostringstream msg;
  msg.precision(4);
  msg << "the joint surface does not cover the specimen: no surface at (" << gap->x() * 1e3 << ", "
      << gap->y() * 1e3 << ") mm of the surface's coordinates, under the specimen centred at ("
      << footprint.centre_x * 1e3 << ", " << footprint.centre_y * 1e3
      << ") mm; the largest rectangle the surface covers is " << mm(r.length, r.width)
      << " centred at (" << r.centre_x * 1e3 << ", " << r.centre_y * 1e3
      << ") mm (crop the surface to it, or centre the specimen on it)";
  throw std::invalid_argument(msg.str());
}

TriangleMesh place_surface(const TriangleMesh& surface, const Model& specimen, double offset,
                           Vec3* translation, const std::optional<Eigen::Vector2d>& centre) {
  if (surface.triangle_count() == 0)
    throw std::invalid_argument("the joint surface has no triangles");
  if (!std::isfinite(offset)) throw std::invalid_argument("the joint offset is not finite");
  if (centre && !centre->allFinite())
    throw std::invalid_argument("the joint's centre is not finite");
  const Extent e = specimen_extent(specimen);
  const Bounds b = surface.bounds();
  const Eigen::Vector2d at =
      centre ? *centre
             : Eigen::Vector2d(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()));
  const Vec3 shift(0.5 * (e.lo.x() + e.hi.x()) - at.x(), 0.5 * (e.lo.y() + e.hi.y()) - at.y(),
                   0.5 * (e.lo.z() + e.hi.z()) + offset - mean_height(surface));
  const Vec3 size = e.hi - e.lo, covers = b.extent();
  if (covers.x() < size.x() || covers.y() < size.y())
    throw std::invalid_argument("the joint surface (" + mm(covers.x(), covers.y()) +
                                ") does not cover the specimen's footprint (" +
                                mm(size.x(), size.y()) + ")");
  // Scans have irregular outlines: every particle centre's plan position must have surface
  // over it, in the surface's own coordinates.
  const Particles& p = specimen.particles;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  double rmin = INFINITY;
  for (size_t k = 0; k < p.size(); ++k) {
    lo = lo.cwiseMin(p.x[k]), hi = hi.cwiseMax(p.x[k]);
    rmin = std::min(rmin, p.r[k]);
  }
  const PlanRectangle footprint{0.5 * (lo.x() + hi.x()) - shift.x(),
                                0.5 * (lo.y() + hi.y()) - shift.y(), hi.x() - lo.x(),
                                hi.y() - lo.y()};
  require_coverage(surface, footprint, 0.5 * rmin);
  TriangleMesh placed = surface;
  for (Vec3& v : placed.vertices) v += shift;
  const double zlo = placed.bounds().min.z(), zhi = placed.bounds().max.z();
  if (zlo <= e.lo.z() || zhi >= e.hi.z())
    throw std::invalid_argument("the joint surface (heights " + std::to_string(zlo * 1e3) + " to " +
                                std::to_string(zhi * 1e3) +
                                " mm once placed) leaves the specimen: use a smaller offset");
  if (translation) *translation = shift;
  return placed;
}

JointReport insert_joint(Model& m, const TriangleMesh& surface, const JointInsertion& spec) {
  if (m.joint || !m.smooth_joints.empty())
    throw std::invalid_argument("the specimen has a joint already");
  const SmoothJointProperties& props = m.material.smooth_joint;
  if (!(props.normal_stiffness > 0.0) || !(props.shear_stiffness > 0.0))
    throw std::invalid_argument(
        "the material's smooth_joint.normal_stiffness and shear_stiffness must be positive");
  if (spec.bonded && (!(props.tensile_strength > 0.0) || !(props.shear_strength > 0.0)))
    throw std::invalid_argument("a bonded joint needs smooth_joint.tensile_strength and "
                                "shear_strength above zero in the material");

  JointReport report;
  auto placed = std::make_shared<const JointSurface>(
      place_surface(surface, m, spec.offset, &report.translation, spec.centre));
  const JointSurface& js = *placed;
  report.mean_plane_z = mean_height(js.mesh);

  Particles& p = m.particles;
  // The positions at insertion are the joint's reference: smooth joints measure the blocks'
  // approach from them.
  p.x0 = p.x;
  for (size_t k = 0; k < p.size(); ++k) {
    p.side[k] = static_cast<int8_t>(js.side(p.x[k]));
    p.joint_distance[k] = js.distance(p.x[k]);
    ++(p.side[k] > 0 ? report.particles_above : report.particles_below);
  }

  // Bonds across become smooth joints; so do touching contacts across.
  std::vector<std::pair<uint64_t, SmoothJoint>> joints;
  auto make_joint = [&](uint32_t i, uint32_t j, bool bonded) {
    if (i > j) std::swap(i, j);
    const bool i_lower = p.side[i] < p.side[j];
    const Vec3 n = js.normal_between(p.x[i_lower ? i : j], p.x[i_lower ? j : i]);
    SmoothJoint sj;
    sj.i = i;
    sj.j = j;
    sj.normal = i_lower ? n : Vec3(-n);
    sj.bonded = bonded;
    if (bonded) {
      sj.tensile_strength = props.tensile_strength;
      sj.shear_strength = props.shear_strength;
      sj.state = JointState::bonded;
    }
    joints.push_back({id_key(p.id[i], p.id[j]), sj});
  };
  std::vector<ParallelBond> kept;
  kept.reserve(m.bonds.size());
  for (const ParallelBond& b : m.bonds) {
    if (p.side[b.i] == p.side[b.j]) {
      kept.push_back(b);
      continue;
    }
    ++report.bonds_replaced;
    if (b.intact()) make_joint(b.i, b.j, spec.bonded);
  }
  m.bonds.swap(kept);
  std::sort(joints.begin(), joints.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [i, j] : neighbor_pairs(p.x, p.r, 0.0)) {
    if (p.side[i] == p.side[j]) continue;
    const uint64_t key = id_key(p.id[i], p.id[j]);
    auto it = std::lower_bound(joints.begin(), joints.end(), key,
                               [](const auto& a, uint64_t k) { return a.first < k; });
    if (it != joints.end() && it->first == key) continue;
    make_joint(i, j, false);
  }
  std::sort(joints.begin(), joints.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [key, sj] : joints) {
    m.smooth_joints.push_back(sj);
    report.bonded_joints += sj.bonded ? 1 : 0;
  }
  report.smooth_joints = m.smooth_joints.size();

  // Area of the triangles whose centroid lies over the specimen's footprint.
  const Extent e = specimen_extent(m);
  for (size_t t = 0; t < js.mesh.triangle_count(); ++t) {
    const Vec3 c = (js.mesh.corner(t, 0) + js.mesh.corner(t, 1) + js.mesh.corner(t, 2)) / 3.0;
    if (c.x() >= e.lo.x() && c.x() <= e.hi.x() && c.y() >= e.lo.y() && c.y() <= e.hi.y())
      report.joint_area_m2 += js.mesh.area(t);
  }

  m.joint = std::move(placed);
  invalidate_neighbors(m); // the next step lists the pairs across as smooth joints
  return report;
}

} // namespace rj
