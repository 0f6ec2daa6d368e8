#include "surface/height_field.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/parameter_error.hpp"

namespace rj {

size_t HeightField::valid_nodes() const {
  size_t n = 0;
  for (double v : z) n += std::isfinite(v) ? 1 : 0;
  return n;
}

HeightField resample_height_field(const SurfaceLocator& surface, double spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw ParameterError("sampling", "the profile sampling interval must be a positive length");
  const Bounds b = surface.mesh().bounds();
  const Eigen::Vector3d ext = b.extent();
  HeightField hf;
  hf.spacing = spacing;
  // An extent that is a whole number of intervals keeps its last node even when read from a
  // single-precision file (STL, glTF, and assimp itself store floats: 6e-8 relative).
  const double slack = 1 + 1e-6;
  hf.nx = static_cast<size_t>(std::floor(ext.x() / spacing * slack)) + 1;
  hf.ny = static_cast<size_t>(std::floor(ext.y() / spacing * slack)) + 1;
  if (hf.nx < 2 || hf.ny < 2) {
    std::ostringstream msg;
    msg << "a sampling interval of " << spacing * 1e3 << " mm is coarser than the surface ("
        << ext.x() * 1e3 << " mm x " << ext.y() * 1e3 << " mm)";
    throw ParameterError("sampling", msg.str());
  }
  constexpr double max_nodes = 2e8; // 1.6 GB of heights
  if (static_cast<double>(hf.nx) * static_cast<double>(hf.ny) > max_nodes) {
    std::ostringstream msg;
    msg << "a sampling interval of " << spacing * 1e3 << " mm over " << ext.x() * 1e3 << " mm x "
        << ext.y() * 1e3 << " mm needs " << static_cast<double>(hf.nx) * static_cast<double>(hf.ny)
        << " nodes (at most 2e8): coarsen it, or check the surface's length unit";
    throw ParameterError("sampling", msg.str());
  }
  hf.x0 = b.min.x() + 0.5 * (ext.x() - spacing * static_cast<double>(hf.nx - 1));
  hf.y0 = b.min.y() + 0.5 * (ext.y() - spacing * static_cast<double>(hf.ny - 1));
  hf.z.assign(hf.nx * hf.ny, std::numeric_limits<double>::quiet_NaN());
  const auto rows = static_cast<long>(hf.ny);
#pragma omp parallel for schedule(static)
  for (long j = 0; j < rows; ++j) {
    const auto jj = static_cast<size_t>(j);
    for (size_t i = 0; i < hf.nx; ++i) {
      // The slack above can put the outer nodes a millionth of a spacing outside the surface.
      const double x = std::clamp(hf.x(i), b.min.x(), b.max.x());
      const double y = std::clamp(hf.y(jj), b.min.y(), b.max.y());
      if (auto z = surface.height(x, y)) hf.z[jj * hf.nx + i] = *z;
    }
  }
  return hf;
}

} // namespace rj
