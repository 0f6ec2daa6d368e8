#pragma once
// Verlet neighbour pairs: every pair of spheres whose surfaces are closer than the skin.
#include <cstdint>
#include <utility>
#include <vector>

#include "detect/cell_grid.hpp"

namespace rj {

using IndexPair = std::pair<uint32_t, uint32_t>;

// All pairs (i < j) with |xi - xj| < ri + rj + skin, sorted by (i, j). Parallel, and the
// result does not depend on the thread count.
std::vector<IndexPair> neighbor_pairs(const std::vector<Vec3>& x, const std::vector<double>& r,
                                      double skin);

// The same by testing every pair: for verification only.
std::vector<IndexPair> brute_force_pairs(const std::vector<Vec3>& x, const std::vector<double>& r,
                                         double skin);

// Particles in cell order, the longest axis of the box outermost: neighbours end up close in
// memory, and the array splits into layers one cell thick across the longest axis. A pair
// closer than a cell joins particles of the same or of adjacent layers.
struct SpatialOrder {
  std::vector<uint32_t> order;       // new index k holds old particle order[k]
  std::vector<uint32_t> layer_begin; // particles of layer l: [layer_begin[l], layer_begin[l+1])
};
SpatialOrder spatial_order(const std::vector<Vec3>& x, double cell);

} // namespace rj
