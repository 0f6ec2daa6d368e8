#include "surface/triangulate.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rj {
TriangleMesh triangulate_point_cloud(const std::vector<Eigen::Vector3d>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, Kernel>;
  using FaceBase = CGAL::Triangulation_face_base_with_info_2<bool, Kernel>; // info: peeled
  using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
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
  // The convex hull of a scan's outline is not its outline: in plan the rim zig-zags (more so
  // the more the scan was tilted), and Delaunay bridges every notch with thin triangles that
  // stand on edge in 3-D. Peel, from the hull inwards, triangles whose circumradius in plan
  // exceeds 1.5 median edges (an alpha shape restricted to the rim; a grid's triangles have
  // 0.7): interior triangles are never touched.
  std::vector<double> lengths;
  lengths.reserve(static_cast<size_t>(dt.number_of_faces()) * 2);
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e)
    lengths.push_back(std::sqrt(dt.segment(*e).squared_length()));
  std::nth_element(lengths.begin(), lengths.begin() + long(lengths.size() / 2), lengths.end());
  const double alpha = 1.5 * lengths[lengths.size() / 2];
  auto too_wide = [&](Delaunay::Face_handle f) {
    const auto &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
    const double ab = std::sqrt(CGAL::squared_distance(a, b)),
                 bc = std::sqrt(CGAL::squared_distance(b, c)),
                 ca = std::sqrt(CGAL::squared_distance(c, a));
    const double area2 = std::abs(CGAL::area(a, b, c)) * 4; // 4·area
    return !(area2 > 0) || ab * bc * ca / area2 > alpha;
  };
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = false;
  std::vector<Delaunay::Face_handle> rim;
  for (auto f = dt.incident_faces(dt.infinite_vertex()), done = f;;) {
    const auto inner = f->neighbor(f->index(dt.infinite_vertex()));
    if (!dt.is_infinite(inner)) rim.push_back(inner);
    if (++f == done) break;
  }
  while (!rim.empty()) {
    const auto f = rim.back();
    rim.pop_back();
    if (f->info() || !too_wide(f)) continue;
    f->info() = true;
    for (int k = 0; k < 3; ++k) {
      const auto g = f->neighbor(k);
      if (!dt.is_infinite(g) && !g->info()) rim.push_back(g);
    }
  }
  TriangleMesh mesh;
  mesh.vertices = points;
  mesh.triangles.reserve(static_cast<size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    if (!f->info())
      mesh.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  if (mesh.triangles.empty())
    throw std::invalid_argument("the points of the scan leave no triangle after the rim is peeled");
  remove_unused_vertices(mesh);
  return mesh;
}

} // namespace rj
