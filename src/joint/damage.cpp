#include "joint/damage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unordered_map>

#include "joint/joint_surface.hpp"
#include "surface/locator.hpp"

namespace rj {

double default_damage_band(const std::vector<double>& radii) {
  if (radii.empty()) return 1e-3;
  double sum = 0.0;
  for (double r : radii) sum += r;
  return 4.0 * sum / static_cast<double>(radii.size());
}

std::vector<int64_t> crack_counts(const TriangleMesh& surface, const std::vector<Crack>& cracks,
                                  double band_m) {
  if (!(band_m > 0.0)) throw std::invalid_argument("damage band must be positive");
  std::vector<int64_t> counts(surface.triangle_count(), 0);
  if (surface.triangle_count() == 0 || cracks.empty()) return counts;
  const SurfaceLocator locator(surface);
  const Bounds b = surface.bounds();
  const Vec3 e = b.extent();
  const double tx = 1e-9 * e.x(), ty = 1e-9 * e.y();
  for (const Crack& c : cracks) {
    const Vec3& p = c.position;
    if (!p.allFinite()) continue;
    // Beyond the footprint: the nearest point of the footprint, a hair inside its edges.
    const double x = std::clamp(p.x(), b.min.x() + tx, b.max.x() - tx);
    const double y = std::clamp(p.y(), b.min.y() + ty, b.max.y() - ty);
    if (std::hypot(x - p.x(), y - p.y()) > band_m) continue;
    const auto hit = locator.under(x, y);
    if (!hit) continue;
    const double distance = std::abs(p.z() - hit->z) * hit->normal.z();
    if (c.on_joint || distance <= band_m) ++counts[hit->triangle];
  }
  return counts;
}

WallCrackCounts wall_crack_counts(const Model& m, double band_m) {
  if (!m.joint) throw std::invalid_argument("the model has no joint surface");
  const Particles& p = m.particles;
  std::unordered_map<uint32_t, size_t> index;
  for (size_t k = 0; k < p.size(); ++k) index.emplace(p.id[k], k);
  std::vector<Crack> lower, upper;
  for (const Crack& c : m.cracks) {
    const auto a = index.find(c.id_i), b = index.find(c.id_j);
    if (a == index.end() || b == index.end()) continue;
    const size_t i = a->second, j = b->second;
    // Where the bond's contact point was at insertion: halfway across the gap between the two
    // reference spheres.
    const Vec3 d = p.x0[j] - p.x0[i];
    const double len = d.norm();
    const double at = len > 0 ? (p.r[i] + 0.5 * (len - p.r[i] - p.r[j])) / len : 0.5;
    Crack placed = c;
    placed.position = p.x0[i] + at * d;
    if (p.side[i] < 0 || p.side[j] < 0) lower.push_back(placed);
    if (p.side[i] > 0 || p.side[j] > 0) upper.push_back(placed);
  }
  const TriangleMesh& mesh = m.joint->mesh;
  return {crack_counts(mesh, lower, band_m), crack_counts(mesh, upper, band_m)};
}

std::vector<double> damage_per_m2(const TriangleMesh& surface, const std::vector<int64_t>& counts) {
  if (counts.size() != surface.triangle_count())
    throw std::invalid_argument("one crack count per triangle needed");
  std::vector<double> out(counts.size(), 0.0);
  for (size_t t = 0; t < counts.size(); ++t) {
    const double a = surface.area(t);
    out[t] = a > 0.0 ? static_cast<double>(counts[t]) / a : 0.0;
  }
  return out;
}

} // namespace rj
