#pragma once
// Uniform grid of cubic cells over a set of points: particles binned by a counting sort,
// so neighbour search visits only the 27 cells around a particle.
#include <array>
#include <cstdint>
#include <vector>

#include "contact/vec.hpp"

namespace rj {

struct CellGrid {
  Vec3 origin = Vec3::Zero();
  double cell = 1.0;
  std::array<int64_t, 3> dims{1, 1, 1};
  std::vector<uint32_t> cell_begin; // points of cell c: members[cell_begin[c] .. cell_begin[c+1])
  std::vector<uint32_t> members;    // point indices sorted by cell, ascending within a cell
  std::vector<uint32_t> cell_of;    // cell index of each point

  // Bins the points in cells of at least min_cell edge (the edge grows when the box would
  // need far more cells than points, so a few strays cannot blow memory up).
  static CellGrid build(const std::vector<Vec3>& x, double min_cell);
  std::array<int64_t, 3> coords(const Vec3& p) const;
  int64_t index(int64_t cx, int64_t cy, int64_t cz) const {
    return (cz * dims[1] + cy) * dims[0] + cx;
  }
};

} // namespace rj
