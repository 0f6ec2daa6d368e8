#pragma once
// Point-only scans (photogrammetry exports vertices without faces): 2.5-D Delaunay
// triangulation of the points projected on their mean plane, by CGAL.
#include <Eigen/Core>
#include <vector>

#include "surface/mesh.hpp"

namespace rj {

// Triangulates the convex hull of the points seen along the normal of their least-squares
// plane; triangles are wound counter-clockwise seen from the side of that normal that has +z
// (or, for a vertical plane, +x) positive. Points repeating another's plan position are dropped.
// Throws std::invalid_argument when fewer than 3 points or all points are collinear in plan.
TriangleMesh triangulate_point_cloud(const std::vector<Eigen::Vector3d>& points);

} // namespace rj
