#pragma once
// Where a scan really covers the plan: scans have irregular outlines (cut corners, holes), so
// the bounding box says little about where a specimen fits. A grid of nodes `cell` apart is
// tested against the surface; a cell counts as covered when its four corners are.
#include <optional>

#include "surface/mesh.hpp"

namespace rj {

// An axis-aligned rectangle in plan (x along the shear), metres.
struct PlanRectangle {
  double centre_x = 0, centre_y = 0;
  double length = 0, width = 0; // along x and y
  double area() const { return length * width; }
};

// The largest rectangle (by area) of covered cells. Throws std::invalid_argument for a cell that
// is not positive or gives more than 4096 cells along a side, or for a surface that covers no
// cell.
PlanRectangle largest_covered_rectangle(const TriangleMesh& surface, double cell);

// A cell size for the surface: half its mean triangle's plan size, bounded so that the longer
// side holds 200 to 2000 cells (the rectangle found is within a cell of the true one).
double coverage_cell(const TriangleMesh& surface);

// The first point, on a grid `cell` apart over the rectangle (its sides included), with no
// surface over it; std::nullopt when the surface covers all of them.
std::optional<Eigen::Vector2d> uncovered_point(const TriangleMesh& surface,
                                               const PlanRectangle& rectangle, double cell);

} // namespace rj
