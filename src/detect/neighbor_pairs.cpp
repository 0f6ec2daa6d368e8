#include "detect/neighbor_pairs.hpp"

#include <algorithm>

namespace rj {

std::vector<IndexPair> neighbor_pairs(const std::vector<Vec3>& x, const std::vector<double>& r,
                                      double skin) {
  const size_t n = x.size();
  if (n < 2) return {};
  const double rmax = *std::max_element(r.begin(), r.end());
  const CellGrid grid = CellGrid::build(x, 2.0 * rmax + skin);

  // Two passes over the same search (count, then fill) give each particle a fixed slot range,
  // so the output order is independent of scheduling.
  std::vector<uint32_t> count(n + 1, 0);
  std::vector<IndexPair> pairs;
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel for schedule(dynamic, 256)
    for (size_t i = 0; i < n; ++i) {
      const auto c = grid.coords(x[i]);
      uint32_t found = 0;
      IndexPair* out = pass == 1 ? pairs.data() + count[i] : nullptr;
      for (int64_t dz = -1; dz <= 1; ++dz) {
        const int64_t cz = c[2] + dz;
        if (cz < 0 || cz >= grid.dims[2]) continue;
        for (int64_t dy = -1; dy <= 1; ++dy) {
          const int64_t cy = c[1] + dy;
          if (cy < 0 || cy >= grid.dims[1]) continue;
          for (int64_t dx = -1; dx <= 1; ++dx) {
            const int64_t cx = c[0] + dx;
            if (cx < 0 || cx >= grid.dims[0]) continue;
            const int64_t cell = grid.index(cx, cy, cz);
            for (uint32_t m = grid.cell_begin[cell]; m < grid.cell_begin[cell + 1]; ++m) {
              const uint32_t j = grid.members[m];
              if (j <= i) continue;
              const double reach = r[i] + r[j] + skin;
              if ((x[j] - x[i]).squaredNorm() < reach * reach) {
                if (out) out[found] = {static_cast<uint32_t>(i), j};
                ++found;
              }
            }
          }
        }
      }
      if (pass == 0) {
        count[i + 1] = found;
      } else {
        std::sort(out, out + found);
      }
    }
    if (pass == 0) {
      for (size_t i = 0; i < n; ++i) count[i + 1] += count[i];
      pairs.resize(count[n]);
    }
  }
  return pairs;
}

std::vector<IndexPair> brute_force_pairs(const std::vector<Vec3>& x, const std::vector<double>& r,
                                         double skin) {
  std::vector<IndexPair> pairs;
  for (uint32_t i = 0; i < x.size(); ++i)
    for (uint32_t j = i + 1; j < x.size(); ++j) {
      const double reach = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < reach * reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

SpatialOrder spatial_order(const std::vector<Vec3>& x, double cell) {
  SpatialOrder out;
  out.layer_begin.push_back(0);
  if (x.empty()) return out;
  const CellGrid grid = CellGrid::build(x, cell);
  int a0 = 0;
  for (int d = 1; d < 3; ++d)
    if (grid.dims[d] > grid.dims[a0]) a0 = d;
  const int a1 = (a0 + 1) % 3, a2 = (a0 + 2) % 3;
  std::vector<std::pair<int64_t, uint32_t>> keyed(x.size());
  std::vector<int64_t> layer(x.size());
  for (uint32_t k = 0; k < x.size(); ++k) {
    const auto c = grid.coords(x[k]);
    layer[k] = c[a0];
    keyed[k] = {(c[a0] * grid.dims[a1] + c[a1]) * grid.dims[a2] + c[a2], k};
  }
  std::sort(keyed.begin(), keyed.end());
  out.order.resize(x.size());
  for (size_t k = 0; k < x.size(); ++k) {
    out.order[k] = keyed[k].second;
    if (k > 0 && layer[keyed[k].second] != layer[keyed[k - 1].second])
      out.layer_begin.push_back(static_cast<uint32_t>(k));
  }
  out.layer_begin.push_back(static_cast<uint32_t>(x.size()));
  return out;
}

} // namespace rj
