#pragma once
// A triangulated joint surface: shared vertices (SI metres) and index triples.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace rj {

struct Bounds {
  Eigen::Vector3d min{0, 0, 0}, max{0, 0, 0};
  Eigen::Vector3d extent() const { return max - min; }
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles; // counter-clockwise seen from the upper side

  size_t vertex_count() const { return vertices.size(); }
  size_t triangle_count() const { return triangles.size(); }
  const Eigen::Vector3d& corner(size_t t, int k) const { return vertices[triangles[t][k]]; }
  // (b − a) × (c − a) / 2: its length is the area, its direction the normal.
  Eigen::Vector3d area_vector(size_t t) const;
  double area(size_t t) const { return area_vector(t).norm(); }
  // Zero vector for a degenerate triangle.
  Eigen::Vector3d unit_normal(size_t t) const;
  double total_area() const;
  // Area of the triangles projected on the xy plane, upward-facing ones counted positive.
  double projected_area() const;
  Bounds bounds() const; // of the vertices used by triangles, or of all vertices if none
};

// Joins vertices with bitwise-identical coordinates (STL and OBJ arrive as triangle soups).
// Returns the number of vertices removed.
size_t weld_identical_vertices(TriangleMesh& mesh);

// Drops vertices no triangle uses and renumbers the rest in their original order.
void remove_unused_vertices(TriangleMesh& mesh);

} // namespace rj
