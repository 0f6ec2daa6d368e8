#pragma once
// Joint insertion: a conditioned joint surface (rj-import's output) is placed inside a bonded
// specimen, every particle takes its side of it, and every bond or contact between particles
// of opposite sides becomes a smooth joint with the normal of the surface where the segment
// between the centres crosses it.
#include <cstddef>
#include <optional>

#include "model/model.hpp"
#include "surface/coverage.hpp"
#include "surface/mesh.hpp"

namespace rj {

struct JointInsertion {
  double offset = 0.0; // m: the surface's mean plane above the specimen's mid-height
  bool bonded = false; // bonds across the joint become bonded smooth joints (else unbonded)
  // The point of the surface (its own plan coordinates, m) put under the specimen's centre;
  // unset: the centre of the surface's bounding box.
  std::optional<Eigen::Vector2d> centre;
};

struct JointReport {
  size_t smooth_joints = 0;  // made from bonds and touching contacts across the surface
  size_t bonded_joints = 0;  // of which bonded
  size_t bonds_replaced = 0; // parallel bonds that crossed the surface
  size_t particles_above = 0, particles_below = 0;
  double joint_area_m2 = 0.0;      // area of the surface within the specimen's footprint
  double mean_plane_z = 0.0;       // m, where the surface's mean plane was put
  Vec3 translation = Vec3::Zero(); // applied to the surface's coordinates (m)
};

// The surface moved so that its footprint's centre (or the given centre) lies over the
// specimen's and its mean height (area-weighted) at the specimen's mid-height plus the offset.
// Throws std::invalid_argument when it does not cover the specimen's footprint, naming a point
// of the footprint with no surface over it (in the surface's coordinates) and the largest
// rectangle the surface covers.
TriangleMesh place_surface(const TriangleMesh& surface, const Model& specimen, double offset,
                           Vec3* translation = nullptr,
                           const std::optional<Eigen::Vector2d>& centre = std::nullopt);

// Throws std::invalid_argument when a point of the footprint (the surface's plan coordinates),
// on a grid at most `spacing` apart, has no surface over it; the message names the point and
// the largest rectangle the surface covers.
void require_coverage(const TriangleMesh& surface, const PlanRectangle& footprint, double spacing);

// Inserts the joint into a specimen (with no joint yet). Throws std::invalid_argument on a
// surface that does not cover the specimen, or bonded joints without strengths.
JointReport insert_joint(Model& m, const TriangleMesh& surface, const JointInsertion& spec);

} // namespace rj
