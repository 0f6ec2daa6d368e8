#include "surface/mated_walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rj {

double rigid_mated_dilation(const SurfaceLocator& surface, const PlanRect& area, double ds,
                            double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("the sampling spacing must be positive");
  const double x0 = area.x0 + ds, x1 = area.x1;
  if (!(x1 > x0) || !(area.y1 > area.y0))
    throw std::invalid_argument("the walls share no plan area at this shear displacement");
  double best = -std::numeric_limits<double>::infinity();
  auto probe = [&](double x, double y) {
    const auto lower = surface.height(x, y), upper = surface.height(x - ds, y);
    if (lower && upper) best = std::max(best, *lower - *upper);
  };
  const auto nx = static_cast<size_t>(std::ceil((x1 - x0) / spacing));
  const auto ny = static_cast<size_t>(std::ceil((area.y1 - area.y0) / spacing));
  for (size_t b = 0; b <= ny; ++b)
    for (size_t a = 0; a <= nx; ++a)
      probe(std::min(x1, x0 + static_cast<double>(a) * spacing),
            std::min(area.y1, area.y0 + static_cast<double>(b) * spacing));
  // The difference of two piecewise-linear walls peaks at a vertex of one of them: probe the
  // lower wall's vertices and the points under the upper wall's.
  for (const auto& v : surface.mesh().vertices) {
    if (v.y() < area.y0 || v.y() > area.y1) continue;
    if (v.x() >= x0 && v.x() <= x1) probe(v.x(), v.y());
    if (v.x() + ds >= x0 && v.x() + ds <= x1) probe(v.x() + ds, v.y());
  }
  if (!std::isfinite(best)) throw std::invalid_argument("the surface does not cover the area");
  return best;
}

} // namespace rj
