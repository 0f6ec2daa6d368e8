#include "surface/condition.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/parameter_error.hpp"
#include "surface/topology.hpp"

namespace rj {

MeanPlane fit_mean_plane(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("mean plane of a mesh without triangles");
  // Moments about a point inside the surface keep the covariance free of cancellation.
  const Bounds b = mesh.bounds();
  const Eigen::Vector3d ref = 0.5 * (b.min + b.max);
  double area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), facing = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d av = mesh.area_vector(t);
    const double a = av.norm();
    const Eigen::Vector3d p = mesh.corner(t, 0) - ref, q = mesh.corner(t, 1) - ref,
                          r = mesh.corner(t, 2) - ref;
    const Eigen::Vector3d g = (p + q + r) / 3.0;
    // ∫ x xᵀ dA over a triangle = A/12 (Σ vᵢ vᵢᵀ + 9 g gᵀ).
    second += a / 12.0 *
              (p * p.transpose() + q * q.transpose() + r * r.transpose() + 9.0 * g * g.transpose());
    first += a * g;
    area += a;
    facing += av;
  }
  if (!(area > 0)) throw std::invalid_argument("mean plane of a mesh of zero area");
  const Eigen::Vector3d mean = first / area;
  const Eigen::Matrix3d cov = second / area - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  // Orient by the winding; a mesh whose windings cancel out keeps the input's up.
  const double along = n.dot(facing);
  if (std::abs(along) > 1e-6 * area ? along < 0 : n.z() < 0) n = -n;
  return MeanPlane{ref + mean, n};
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform inv;
  inv.rotation = rotation.transpose();
  inv.offset = -(inv.rotation * offset);
  return inv;
}

void transform_mesh(TriangleMesh& mesh, const RigidTransform& transform) {
  for (auto& p : mesh.vertices) p = transform.apply(p);
}

Leveling level_surface(TriangleMesh& mesh, double shear_azimuth) {
  Leveling lv;
  lv.plane = fit_mean_plane(mesh);
  const Eigen::Vector3d n = lv.plane.normal;
  lv.tilt = std::acos(std::clamp(n.z(), -1.0, 1.0));
  const Eigen::Matrix3d to_level =
      Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d reference = Eigen::Vector3d::UnitX() - n.x() * n;
  if (reference.norm() < 1e-6) reference = Eigen::Vector3d::UnitY() - n.y() * n;
  const Eigen::Vector3d r = to_level * reference.normalized();
  const double heading = std::atan2(r.y(), r.x()) + shear_azimuth;
  const Eigen::Matrix3d to_shear =
      Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  lv.transform.rotation = to_shear * to_level;
  lv.transform.offset = -(lv.transform.rotation * lv.plane.centroid);
  transform_mesh(mesh, lv.transform);
  // Centre in plan on the bounding rectangle; the mean plane stays at z = 0.
  const Bounds b = mesh.bounds();
  Eigen::Vector3d shift = -0.5 * (b.min + b.max);
  shift.z() = 0;
  for (auto& p : mesh.vertices) p += shift;
  lv.transform.offset += shift;
  return lv;
}

namespace {

using Polygon = std::vector<Eigen::Vector3d>;

bool lex_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// Keeps the part of a convex polygon where sign·p[axis] <= limit. The cut point of an edge is
// computed from its endpoints in a fixed order, so the two triangles sharing the edge produce
// bitwise the same vertex and the cropped mesh welds back together.
Polygon clip(const Polygon& in, int axis, double sign, double limit) {
  Polygon out;
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = in[i];
    const Eigen::Vector3d& q = in[(i + 1) % n];
    const bool p_in = sign * p[axis] <= limit, q_in = sign * q[axis] <= limit;
    if (p_in) out.push_back(p);
    if (p_in != q_in) {
      const Eigen::Vector3d& u = lex_less(p, q) ? p : q;
      const Eigen::Vector3d& v = lex_less(p, q) ? q : p;
      const double s = (sign * limit - u[axis]) / (v[axis] - u[axis]);
      Eigen::Vector3d cut = u + s * (v - u);
      cut[axis] = sign * limit;
      out.push_back(cut);
    }
  }
  return out;
}

} // namespace

void crop_to_rectangle(TriangleMesh& mesh, double length, double width) {
  crop_to_rectangle(mesh, PlanRectangle{0, 0, length, width});
}

void crop_to_rectangle(TriangleMesh& mesh, const PlanRectangle& r) {
  const double length = r.length, width = r.width, cx = r.centre_x, cy = r.centre_y;
  if (!(length > 0) || !(width > 0))
    throw ParameterError("crop", "the crop's length and width must be positive");
  const Bounds b = mesh.bounds();
  const Eigen::Vector3d ext = b.extent();
  const double slack = 1e-9 * std::max(ext.x(), ext.y());
  if (cx - length / 2 < b.min.x() - slack || cx + length / 2 > b.max.x() + slack ||
      cy - width / 2 < b.min.y() - slack || cy + width / 2 > b.max.y() + slack) {
    std::ostringstream msg;
    msg << "the crop " << length * 1e3 << " mm x " << width * 1e3 << " mm";
    if (cx != 0 || cy != 0) msg << " centred at (" << cx * 1e3 << ", " << cy * 1e3 << ") mm";
    msg << " exceeds the conditioned surface's extent " << ext.x() * 1e3 << " mm x "
        << ext.y() * 1e3 << " mm";
    throw ParameterError("crop", msg.str());
  }
  // Cut in the rectangle's own frame, then put the pieces back where they were.
  std::vector<Eigen::Vector3d> local = mesh.vertices;
  for (Eigen::Vector3d& v : local) v -= Eigen::Vector3d(cx, cy, 0);
  TriangleMesh out;
  for (const auto& t : mesh.triangles) {
    Polygon poly{local[t[0]], local[t[1]], local[t[2]]};
    bool inside = true;
    for (const auto& p : poly)
      inside = inside && std::abs(p.x()) <= length / 2 && std::abs(p.y()) <= width / 2;
    if (!inside) {
      poly = clip(poly, 0, 1, length / 2);
      poly = clip(poly, 0, -1, length / 2);
      poly = clip(poly, 1, 1, width / 2);
      poly = clip(poly, 1, -1, width / 2);
    }
    if (poly.size() < 3) continue;
    const auto base = static_cast<uint32_t>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), poly.begin(), poly.end());
    for (uint32_t k = 1; k + 1 < poly.size(); ++k)
      out.triangles.push_back({base, base + k, base + k + 1});
  }
  for (Eigen::Vector3d& v : out.vertices) v += Eigen::Vector3d(cx, cy, 0);
  weld_identical_vertices(out);
  repair_mesh(out); // drops the slivers left where a triangle only touched the rectangle
  if (out.triangles.empty()) throw ParameterError("crop", "the crop leaves no surface");
  mesh = std::move(out);
}

} // namespace rj
