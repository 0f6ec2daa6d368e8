#pragma once
// Rigid mated walls: the closed form that a sheared rough joint is checked against. The upper
// wall is the lower one moved by ds along +x; rigid, it rides on the highest point of the
// difference of the two over the plan area they share:
//   v(ds) = max over (x, y) of z(x, y) - z(x - ds, y).
// On a saw-tooth of angle i and wavelength L this is tan i min(ds, L - ds); on a sinusoid of
// amplitude a, 2a sin(pi ds / L). Walls that deform or break ride lower, never higher.
#include "surface/locator.hpp"

namespace rj {

struct PlanRect {
  double x0, x1, y0, y1; // m
};

// v(ds) over the lower wall's plan area `area` (only where both walls are: x >= x0 + ds),
// sampled on a grid of the given spacing (m) and at the surface's vertices. Throws
// std::invalid_argument when the walls share no area or the spacing is not positive.
double rigid_mated_dilation(const SurfaceLocator& surface, const PlanRect& area, double ds,
                            double spacing);

} // namespace rj
