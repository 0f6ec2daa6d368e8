#include "model/wall.hpp"

#include <algorithm>
#include <cmath>

namespace rj {

namespace {

// Offset of p from a jaw's axis, perpendicular to it.
Vec3 from_axis(const Wall& w, const Vec3& p) {
  const Vec3 d = p - (w.point + w.jaw_radius * w.normal);
  return d - d.dot(w.axis_u) * w.axis_u;
}

} // namespace

double Wall::distance(const Vec3& p) const {
  if (!curved()) return (p - point).dot(normal);
  return jaw_radius - from_axis(*this, p).norm();
}

Vec3 Wall::normal_at(const Vec3& p) const {
  if (!curved()) return normal;
  const Vec3 d = from_axis(*this, p);
  const double n = d.norm();
  return n > 0.0 ? Vec3(-d / n) : normal;
}

Wall::Touch Wall::touch(const Vec3& p) const {
  if (curved() || !finite) return {normal_at(p), distance(p), covers(p)};
  const Vec3 d = p - point;
  const Vec3 v = axis_v();
  const double a = d.dot(axis_u), b = d.dot(v);
  const double ca = std::clamp(a, -half_u, half_u), cb = std::clamp(b, -half_v, half_v);
  if (ca == a && cb == b) { // a plate: a grain that got behind it meets its back face
    const double h = d.dot(normal);
    return {h >= 0.0 ? normal : Vec3(-normal), std::abs(h), true};
  }
  const Vec3 from_rim = d - ca * axis_u - cb * v; // from the rim's nearest point to p
  const double r = from_rim.norm();
  if (!(r > 0.0)) return {normal, 0.0, true};
  return {from_rim / r, r, true};
}

bool Wall::covers(const Vec3& p, double margin) const {
  if (curved()) {
    // Angle of p about the axis, from the apex: within the arc widened by the margin.
    const Vec3 d = from_axis(*this, p);
    const double angle = std::atan2(d.dot(axis_v()), -d.dot(normal));
    if (std::abs(angle) > jaw_half_angle + margin / jaw_radius) return false;
    return !finite || std::abs((p - point).dot(axis_u)) <= half_u + margin;
  }
  if (!finite) return true;
  const Vec3 d = p - point;
  return std::abs(d.dot(axis_u)) <= half_u + margin && std::abs(d.dot(axis_v())) <= half_v + margin;
}

Wall Wall::plane(std::string name, const Vec3& point, const Vec3& normal) {
  Wall w;
  w.name = std::move(name);
  w.point = point;
  w.normal = normal.normalized();
  const Vec3 trial = std::abs(w.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  w.axis_u = (trial - trial.dot(w.normal) * w.normal).normalized();
  return w;
}

Wall Wall::rectangle(std::string name, const Vec3& centre, const Vec3& normal, const Vec3& axis_u,
                     double half_u, double half_v) {
  Wall w;
  w.name = std::move(name);
  w.point = centre;
  w.normal = normal.normalized();
  w.axis_u = (axis_u - axis_u.dot(w.normal) * w.normal).normalized();
  w.finite = true;
  w.half_u = half_u;
  w.half_v = half_v;
  w.area = 4.0 * half_u * half_v;
  return w;
}

Wall Wall::jaw(std::string name, const Vec3& apex, const Vec3& normal, const Vec3& axis,
               double radius, double half_angle) {
  Wall w;
  w.name = std::move(name);
  w.point = apex;
  w.normal = normal.normalized();
  w.axis_u = (axis - axis.dot(w.normal) * w.normal).normalized();
  w.jaw_radius = radius;
  w.jaw_half_angle = half_angle;
  return w;
}

} // namespace rj
