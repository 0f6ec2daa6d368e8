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

// A permutation that puts particles in cell order (cells in z, y, x-major order, particles by
// their current index within a cell): neighbours end up close in memory.
std::vector<uint32_t> spatial_order(const std::vector<Vec3>& x, double cell);

} // namespace rj
