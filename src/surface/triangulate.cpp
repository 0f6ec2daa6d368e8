#include "surface/triangulate.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <utility>

namespace rj {

TriangleMesh triangulate_point_cloud(const std::vector<Eigen::Vector3d>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, Kernel>;
  using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
  using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

  if (points.size() < 3)
    throw std::invalid_argument("a point-only scan needs at least 3 points to triangulate");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (std::abs(n.z()) > 1e-9 ? n.z() < 0 : n.x() < 0) n = -n;
  // Right-handed plan basis (u, v, n): counter-clockwise in (u, v) winds towards n.
  Eigen::Vector3d u = eig.eigenvectors().col(2);
  u = (u - u.dot(n) * n).normalized();
  const Eigen::Vector3d v = n.cross(u);

  std::vector<std::pair<Kernel::Point_2, uint32_t>> plan;
  plan.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - mean;
    plan.emplace_back(Kernel::Point_2(d.dot(u), d.dot(v)), static_cast<uint32_t>(i));
  }
  Delaunay dt;
  dt.insert(plan.begin(), plan.end());
  if (dt.dimension() < 2)
    throw std::invalid_argument("the points of the scan are collinear: nothing to triangulate");
  TriangleMesh mesh;
  mesh.vertices = points;
  mesh.triangles.reserve(static_cast<size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    mesh.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  remove_unused_vertices(mesh);
  return mesh;
}

} // namespace rj
