#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rj::render {

View parse_view(const std::string& name) {
  if (name == "iso") return View::iso;
  if (name == "top") return View::top;
  if (name == "front") return View::front;
  if (name == "section") return View::section;
  throw std::invalid_argument("unknown view '" + name + "' (choose iso, top, front or section)");
}

std::string to_string(View view) {
  switch (view) {
  case View::iso:
    return "iso";
  case View::top:
    return "top";
  case View::front:
    return "front";
  case View::section:
    return "section";
  }
  return "?";
}

namespace {

Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
  const double l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

} // namespace

Camera camera_for(View view, const std::array<double, 6>& b, double aspect, double margin,
                  double reserve_right) {
  if (!(aspect > 0.0)) throw std::invalid_argument("image aspect must be positive");
  if (!(reserve_right >= 0.0 && reserve_right < 0.9))
    throw std::invalid_argument("reserve_right must be in [0, 0.9)");
  const Vec3 centre{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  Vec3 forward{0, 1, 0}, up{0, 0, 1};
  switch (view) {
  case View::iso:
    forward = unit({-1, 1, -1});
    up = {0, 0, 1};
    break;
  case View::top:
    forward = {0, 0, -1};
    up = {0, 1, 0};
    break;
  case View::front:
  case View::section:
    forward = {0, 1, 0};
    up = {0, 0, 1};
    break;
  }
  const Vec3 right = unit(cross(forward, up));
  up = cross(right, forward);

  // Extent of the box's corners across the view, so that the frame fits in both directions.
  double half_w = 0.0, half_h = 0.0, depth = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner{b[i & 1 ? 1 : 0], b[i & 2 ? 3 : 2], b[i & 4 ? 5 : 4]};
    const Vec3 d = sub(corner, centre);
    half_w = std::max(half_w, std::abs(dot(d, right)));
    half_h = std::max(half_h, std::abs(dot(d, up)));
    depth = std::max(depth, std::abs(dot(d, forward)));
  }
  Camera cam;
  cam.parallel = true;
  const double fill = std::max(1e-6, 1.0 - 2.0 * margin);
  const double free_aspect = aspect * (1.0 - reserve_right);
  cam.parallel_scale = std::max({half_h, half_w / free_aspect, 1e-12}) / fill;
  // Centre the box in the free part: move the camera right by half the reserved width.
  const double shift = reserve_right * cam.parallel_scale * aspect;
  const Vec3 centre_seen{centre[0] + shift * right[0], centre[1] + shift * right[1],
                         centre[2] + shift * right[2]};
  // Far enough to be outside the box; with parallel projection the distance sets no scale.
  const double dist = 2.0 * std::max({depth, half_w, half_h, 1e-9}) + 1e-9;
  cam.focal_point = centre_seen;
  cam.position = {centre_seen[0] - forward[0] * dist, centre_seen[1] - forward[1] * dist,
                  centre_seen[2] - forward[2] * dist};
  cam.view_up = up;
  return cam;
}

Plane section_plane(const std::array<double, 6>& b) {
  return Plane{{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2}, {0, 1, 0}};
}

double pixels_per_metre(const Camera& camera, int image_height) {
  if (!camera.parallel) throw std::invalid_argument("pixels per metre needs a parallel camera");
  return image_height / (2.0 * camera.parallel_scale);
}

std::array<double, 2> project(const Camera& camera, const Vec3& point, int width, int height) {
  const double ppm = pixels_per_metre(camera, height);
  const Vec3 forward = unit(sub(camera.focal_point, camera.position));
  const Vec3 right = unit(cross(forward, camera.view_up));
  const Vec3 up = cross(right, forward);
  const Vec3 d = sub(point, camera.focal_point);
  return {width / 2.0 + dot(d, right) * ppm, height / 2.0 - dot(d, up) * ppm};
}

} // namespace rj::render
