#include "surface/triangulate.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Eigenvalues>
#include <map>
#include <stdexcept>
#include <utility>

namespace rj {
namespace {

// The convex hull of a scan's outline is never exactly straight in plan, so Delaunay fills
// its notches with slivers that stand nearly on edge (a whole tooth of a profile as one
// vertical triangle). Peel, from the boundary inwards, triangles within 0.06° of vertical:
// a scanned joint has no such faces that are not on the hull.
void peel_hull_slivers(TriangleMesh& mesh, const Eigen::Vector3d& normal) {
  constexpr double min_plan_ratio = 1e-3; // |plan area| / area, the cosine of the dip
  auto sliver = [&](size_t t) {
    const Eigen::Vector3d av = mesh.area_vector(t);
    return std::abs(av.dot(normal)) <= min_plan_ratio * av.norm();
  };
  std::vector<char> removed(mesh.triangles.size(), 0);
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  auto on_boundary = [&](uint32_t t) {
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      size_t live = 0;
      for (uint32_t u : edges[{std::min(a, b), std::max(a, b)}]) live += removed[u] ? 0 : 1;
      if (live == 1) return true;
    }
    return false;
  };
  std::vector<uint32_t> queue;
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    if (sliver(t) && on_boundary(t)) queue.push_back(t);
  while (!queue.empty()) {
    const uint32_t t = queue.back();
    queue.pop_back();
    if (removed[t]) continue;
    removed[t] = 1;
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      for (uint32_t u : edges[{std::min(a, b), std::max(a, b)}])
        if (!removed[u] && sliver(u) && on_boundary(u)) queue.push_back(u);
    }
  }
  std::vector<std::array<uint32_t, 3>> kept;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!removed[t]) kept.push_back(mesh.triangles[t]);
  mesh.triangles = std::move(kept);
}

} // namespace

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
  peel_hull_slivers(mesh, n);
  remove_unused_vertices(mesh);
  return mesh;
}

} // namespace rj
