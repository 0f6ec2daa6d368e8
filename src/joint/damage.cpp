#include "joint/damage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
