#pragma once
// A regular-grid resampling z(x, y) of a conditioned surface, the basis of profile roughness.
#include <cmath>
#include <cstddef>
#include <vector>

#include "surface/locator.hpp"

namespace rj {

struct HeightField {
  double x0 = 0, y0 = 0; // position of node (0, 0), metres
  double spacing = 0;    // sampling interval, metres
  size_t nx = 0, ny = 0;
  std::vector<double> z; // row-major (index j·nx + i), NaN where the surface does not extend

  double at(size_t i, size_t j) const { return z[j * nx + i]; }
  double x(size_t i) const { return x0 + spacing * static_cast<double>(i); }
  double y(size_t j) const { return y0 + spacing * static_cast<double>(j); }
  size_t valid_nodes() const;
};

// Samples the upper envelope of the surface at nodes spaced `spacing` apart, the node grid
// centred on the surface's extent in plan. Throws std::invalid_argument when the spacing is not
// positive or leaves fewer than 2 nodes along either axis.
HeightField resample_height_field(const SurfaceLocator& surface, double spacing);

} // namespace rj
