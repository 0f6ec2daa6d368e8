#include "detect/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rj {

std::array<int64_t, 3> CellGrid::coords(const Vec3& p) const {
  std::array<int64_t, 3> c;
  for (int d = 0; d < 3; ++d) {
    const auto k = static_cast<int64_t>(std::floor((p[d] - origin[d]) / cell));
    c[d] = std::clamp<int64_t>(k, 0, dims[d] - 1);
  }
  return c;
}

CellGrid CellGrid::build(const std::vector<Vec3>& x, double min_cell) {
  if (!(min_cell > 0.0)) throw std::invalid_argument("cell grid: cell size must be positive");
  CellGrid g;
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (!x.empty()) {
    lo = hi = x[0];
    for (const Vec3& p : x) {
      if (!p.allFinite()) throw std::runtime_error("a particle position is not finite (NaN or infinite): the model has become unstable");
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  g.origin = lo;
  g.cell = min_cell;
  const double max_cells = 8.0 * static_cast<double>(std::max<size_t>(x.size(), 1)) + 64.0;
  for (;;) {
    double count = 1.0;
    for (int d = 0; d < 3; ++d) count *= std::floor((hi[d] - lo[d]) / g.cell) + 1.0;
    if (count <= max_cells) break;
    g.cell *= 1.25;
  }
  for (int d = 0; d < 3; ++d)
    g.dims[d] = static_cast<int64_t>(std::floor((hi[d] - lo[d]) / g.cell)) + 1;
  const size_t ncells = static_cast<size_t>(g.dims[0] * g.dims[1] * g.dims[2]);
  g.cell_of.resize(x.size());
  g.cell_begin.assign(ncells + 1, 0);
  for (size_t k = 0; k < x.size(); ++k) {
    const auto c = g.coords(x[k]);
    g.cell_of[k] = static_cast<uint32_t>(g.index(c[0], c[1], c[2]));
    ++g.cell_begin[g.cell_of[k] + 1];
  }
  for (size_t c = 0; c < ncells; ++c) g.cell_begin[c + 1] += g.cell_begin[c];
  g.members.resize(x.size());
  std::vector<uint32_t> fill(g.cell_begin.begin(), g.cell_begin.end() - 1);
  for (size_t k = 0; k < x.size(); ++k) g.members[fill[g.cell_of[k]]++] = static_cast<uint32_t>(k);
  return g;
}

} // namespace rj
