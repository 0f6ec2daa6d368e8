#include "model/wall.hpp"

#include <cmath>

namespace rj {

bool Wall::covers(const Vec3& p, double margin) const {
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

} // namespace rj
