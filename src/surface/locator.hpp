#pragma once
// Fast geometric queries on a conditioned joint surface (a height field over the xy plane):
// the height z(x, y), the triangle and its normal under a point, and the triangle a segment
// crosses. A uniform 2-D grid of cells over the xy extent lists the triangles whose xy bounding
// box overlaps each cell (compressed rows), so a query touches only a handful of triangles.
//
// Typical use by the specimen code (joint insertion, joint-side labelling, smooth joints):
//   rj::TriangleMesh surface = rj::load_surface("joint.vtp");   // surface/import.hpp
//   rj::SurfaceLocator where(surface);
//   if (auto hit = where.under(x, y)) { hit->z; hit->normal; hit->triangle; }
//   double above = where.height_above(p);          // > 0: upper block, < 0: lower block
//   if (auto cut = where.crossing(p_lower, p_upper)) { cut->normal; cut->point; cut->t; }
//
// The locator keeps a reference to the mesh: the mesh must outlive it and stay unchanged.
// All queries are const and thread-safe.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "surface/mesh.hpp"

namespace rj {

class SurfaceLocator {
public:
  // cells_per_triangle sets the grid density (cells ≈ factor × triangles).
  explicit SurfaceLocator(const TriangleMesh& mesh, double cells_per_triangle = 0.5);

  struct PointHit {
    uint32_t triangle;      // index into mesh.triangles
    double z;               // height of the surface at (x, y), metres
    Eigen::Vector3d normal; // unit normal of that triangle, oriented upwards (n.z >= 0)
  };
  // The uppermost triangle whose xy projection contains (x, y) (edges included, to 1e-10 of
  // the triangle's size); std::nullopt outside the surface or over a hole. Triangles standing
  // vertically (zero area in plan) never answer: they define no height.
  std::optional<PointHit> under(double x, double y) const;
  // The same answer, first trying the triangle that an earlier query of a point nearby found
  // (hint, which this updates; start from no_hint). When no two triangles overlap in plan, a
  // point well inside that triangle (every barycentric coordinate at least 1e-6) lies in no
  // other, so the grid is not searched: the smooth joints ask for the walls under points that
  // move by a fraction of a grain per thousand steps.
  static constexpr uint32_t no_hint = UINT32_MAX;
  std::optional<PointHit> under(double x, double y, uint32_t& hint) const;
  // Whether the interiors of two triangles overlap in plan (a fold or an overhang).
  bool overlaps_in_plan() const { return overlaps_in_plan_; }
  std::optional<double> height(double x, double y) const;
  // p.z − z(p.x, p.y): positive above the surface (upper block), negative below; NaN where the
  // surface does not extend.
  double height_above(const Eigen::Vector3d& p) const;

  struct SegmentHit {
    uint32_t triangle;
    double t;               // a + t (b − a) is the crossing point, 0 <= t <= 1
    Eigen::Vector3d point;  // the crossing point
    Eigen::Vector3d normal; // unit normal of the triangle crossed, oriented upwards
  };
  // The crossing of segment [a, b] with the surface nearest to a (vertical triangles included),
  // or std::nullopt when the segment does not meet the surface.
  std::optional<SegmentHit> crossing(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  const TriangleMesh& mesh() const { return mesh_; }
  // Grid geometry, for tests and diagnostics.
  double cell_size() const { return cell_; }
  size_t cells_x() const { return nx_; }
  size_t cells_y() const { return ny_; }

private:
  const TriangleMesh& mesh_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  size_t nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_; // CSR row starts, size nx*ny + 1
  std::vector<uint32_t> items_; // triangle indices
  // Height range of each cell's triangles, so that a segment passing above or below a cell
  // skips its triangles.
  std::vector<float> z_low_, z_high_;
  // Each triangle in plan, solved once: the smooth joints look two heights up per contact and
  // step, so the point-in-triangle test is a few products, without a division.
  struct PlanTriangle {
    double ax, ay, az;   // corner a
    double cy_ay, cx_ax; // (c - a) in plan, for l1
    double bx_ax, by_ay; // (b - a) in plan, for l2
    double bz_az, cz_az; // the heights of b and c over a
    double inv_det;      // 0 for a triangle standing vertically (no area in plan)
    Eigen::Vector3d up;  // unit normal, oriented upwards
  };
  std::vector<PlanTriangle> plan_;
  bool overlaps_in_plan_ = false;
  bool triangles_overlap_in_plan(uint32_t a, uint32_t b) const;
  bool find_overlaps_in_plan() const;
  // In the header so that the queries inline them (two per height looked up).
  size_t cell_x(double x) const { return cell_index(x - x0_, nx_); }
  size_t cell_y(double y) const { return cell_index(y - y0_, ny_); }
  size_t cell_index(double offset, size_t cells) const {
    const double c = std::floor(offset / cell_);
    return c <= 0 ? 0 : std::min(cells - 1, static_cast<size_t>(c));
  }
  // Height and hit test for one triangle in plan; false when (x, y) is outside it.
  // lowest: the smallest barycentric coordinate accepted.
  bool plan_contains(uint32_t t, double x, double y, double lowest, double& z) const;
  bool segment_hits(uint32_t t, const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                    double& t_hit) const;
  Eigen::Vector3d upward_normal(uint32_t t) const;
};

} // namespace rj
