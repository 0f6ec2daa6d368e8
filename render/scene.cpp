#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rj::render {

namespace {

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}

void check_colours(size_t n_colours, size_t n_items, const std::string& what) {
  if (n_colours != n_items && n_colours != 1)
    throw std::invalid_argument(what + ": " + std::to_string(n_colours) + " colours for " +
                                std::to_string(n_items) + " items (need one each, or one)");
}

void check_radius(double r, const std::string& what) {
  if (!std::isfinite(r) || r < 0.0)
    throw std::invalid_argument(what + ": bad radius " + std::to_string(r));
}

Rgb colour_of(const std::vector<Rgb>& colours, size_t i) {
  return colours.size() == 1 ? colours[0] : colours[i];
}

} // namespace

void Mesh::add_polygon(std::initializer_list<int64_t> ids) {
  connectivity.insert(connectivity.end(), ids.begin(), ids.end());
  offsets.push_back(static_cast<int64_t>(connectivity.size()));
}

void Scene::validate() const {
  for (size_t k = 0; k < spheres.size(); ++k) {
    const Spheres& s = spheres[k];
    const std::string what = "sphere set " + std::to_string(k);
    if (s.radii.size() != s.centres.size())
      throw std::invalid_argument(what + ": " + std::to_string(s.radii.size()) + " radii for " +
                                  std::to_string(s.centres.size()) + " centres");
    check_colours(s.colours.size(), s.centres.size(), what);
    for (double r : s.radii) check_radius(r, what);
  }
  for (size_t k = 0; k < discs.size(); ++k) {
    const Discs& d = discs[k];
    const std::string what = "disc set " + std::to_string(k);
    if (d.radii.size() != d.centres.size() || d.normals.size() != d.centres.size())
      throw std::invalid_argument(what + ": centres, normals and radii differ in number");
    check_colours(d.colours.size(), d.centres.size(), what);
    for (double r : d.radii) check_radius(r, what);
    for (const Vec3& n : d.normals)
      if (!(norm(n) > 0.0) || !std::isfinite(norm(n)))
        throw std::invalid_argument(what + ": zero or non-finite normal");
    if (d.segments < 3) throw std::invalid_argument(what + ": fewer than 3 segments per disc");
    if (!(d.thickness >= 0.0) || !std::isfinite(d.thickness) || !(d.section_slab >= 0.0) ||
        !std::isfinite(d.section_slab))
      throw std::invalid_argument(what + ": bad thickness or section slab");
  }
  for (size_t k = 0; k < meshes.size(); ++k) {
    const Mesh& m = meshes[k];
    const std::string what = "mesh " + std::to_string(k);
    check_colours(m.colours.size(), m.polygon_count(), what);
    int64_t begin = 0;
    for (int64_t end : m.offsets) {
      if (end - begin < 3 || end > static_cast<int64_t>(m.connectivity.size()))
        throw std::invalid_argument(what + ": bad polygon offsets");
      begin = end;
    }
    for (int64_t id : m.connectivity)
      if (id < 0 || id >= static_cast<int64_t>(m.points.size()))
        throw std::invalid_argument(what + ": point index " + std::to_string(id) + " out of range");
  }
  for (size_t k = 0; k < lines.size(); ++k) {
    const Lines& l = lines[k];
    const std::string what = "line set " + std::to_string(k);
    check_colours(l.colours.size(), l.segments.size(), what);
    for (const auto& seg : l.segments)
      for (int64_t id : seg)
        if (id < 0 || id >= static_cast<int64_t>(l.points.size()))
          throw std::invalid_argument(what + ": point index " + std::to_string(id) +
                                      " out of range");
  }
}

bool Scene::has_geometry() const {
  auto any = [](const auto& sets, auto count) {
    return std::any_of(sets.begin(), sets.end(), [&](const auto& x) { return count(x) > 0; });
  };
  return any(spheres, [](const Spheres& s) { return s.centres.size(); }) ||
         any(discs, [](const Discs& d) { return d.centres.size(); }) ||
         any(meshes, [](const Mesh& m) { return m.polygon_count(); }) ||
         any(lines, [](const Lines& l) { return l.segments.size(); });
}

void Scene::add_geometry(const Scene& other) {
  spheres.insert(spheres.end(), other.spheres.begin(), other.spheres.end());
  discs.insert(discs.end(), other.discs.begin(), other.discs.end());
  meshes.insert(meshes.end(), other.meshes.begin(), other.meshes.end());
  lines.insert(lines.end(), other.lines.begin(), other.lines.end());
}

std::array<double, 6> Scene::bounds() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> b{inf, -inf, inf, -inf, inf, -inf};
  auto grow = [&b](const Vec3& p, double r) {
    for (int a = 0; a < 3; ++a) {
      b[2 * a] = std::min(b[2 * a], p[a] - r);
      b[2 * a + 1] = std::max(b[2 * a + 1], p[a] + r);
    }
  };
  for (const Spheres& s : spheres)
    for (size_t i = 0; i < s.centres.size(); ++i) grow(s.centres[i], s.radii[i]);
  for (const Discs& d : discs)
    for (size_t i = 0; i < d.centres.size(); ++i) grow(d.centres[i], d.radii[i]);
  for (const Mesh& m : meshes)
    for (const Vec3& p : m.points) grow(p, 0.0);
  for (const Lines& l : lines)
    for (const Vec3& p : l.points) grow(p, 0.0);
  if (frame) {
    grow({(*frame)[0], (*frame)[2], (*frame)[4]}, 0.0);
    grow({(*frame)[1], (*frame)[3], (*frame)[5]}, 0.0);
  }
  if (b[0] > b[1]) throw std::runtime_error("nothing to draw: the scene is empty");
  return b;
}

Scene section(const Scene& scene, const Plane& plane) {
  const double len = norm(plane.normal);
  if (!(len > 0.0)) throw std::invalid_argument("section plane has a zero normal");
  const Vec3 n{plane.normal[0] / len, plane.normal[1] / len, plane.normal[2] / len};
  auto distance = [&](const Vec3& p) {
    return (p[0] - plane.origin[0]) * n[0] + (p[1] - plane.origin[1]) * n[1] +
           (p[2] - plane.origin[2]) * n[2];
  };

  Scene out;
  out.background = scene.background;
  out.colour_bar = scene.colour_bar;
  out.legend = scene.legend;
  out.scale_bar = scene.scale_bar;
  out.meshes = scene.meshes;
  out.lines = scene.lines;
  out.clip = Plane{plane.origin, n};
  out.frame = scene.frame;

  for (const Spheres& s : scene.spheres) {
    // A flat-shaded sphere of the cut radius centred in the plane, seen along the normal, is
    // exactly the cut disc, and it keeps the impostor's speed.
    Spheres cut;
    cut.lit = false;
    for (size_t i = 0; i < s.centres.size(); ++i) {
      const double d = distance(s.centres[i]);
      const double r = s.radii[i];
      if (std::abs(d) >= r) continue;
      const Vec3& c = s.centres[i];
      cut.centres.push_back({c[0] - d * n[0], c[1] - d * n[1], c[2] - d * n[2]});
      cut.radii.push_back(std::sqrt(r * r - d * d));
      cut.colours.push_back(colour_of(s.colours, i));
    }
    if (!cut.centres.empty()) out.spheres.push_back(std::move(cut));
  }
  for (const Discs& d : scene.discs) {
    Discs kept;
    kept.segments = d.segments;
    kept.thickness = d.thickness;
    kept.section_slab = d.section_slab;
    for (size_t i = 0; i < d.centres.size(); ++i) {
      const double nl = norm(d.normals[i]);
      const double c = dot(d.normals[i], n) / nl;
      // The disc reaches the plane when its centre is within r·sin(angle between normals)
      // (plus half a cylinder's height times the cosine).
      const double reach =
          d.radii[i] * (std::sqrt(std::max(0.0, 1.0 - c * c)) + 0.5 * d.thickness * std::abs(c));
      if (std::abs(distance(d.centres[i])) > std::max(reach, d.section_slab * d.radii[i])) continue;
      kept.centres.push_back(d.centres[i]);
      kept.normals.push_back(d.normals[i]);
      kept.radii.push_back(d.radii[i]);
      kept.colours.push_back(colour_of(d.colours, i));
    }
    if (!kept.centres.empty()) out.discs.push_back(std::move(kept));
  }
  return out;
}

} // namespace rj::render
