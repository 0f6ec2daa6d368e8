#pragma once
// Conditioning: bring a scanned joint into the shear box's frame. The least-squares mean plane
// becomes z = 0 with its normal along +z, the surface is centred on the origin in plan, the
// shear direction becomes +x, and an optional crop keeps a rectangle.
#include <Eigen/Core>
#include <optional>

#include "surface/coverage.hpp"
#include "surface/mesh.hpp"

namespace rj {

struct MeanPlane {
  Eigen::Vector3d centroid; // area-weighted centroid of the surface
  Eigen::Vector3d normal;   // unit; on the side the triangles face (their winding)
};

// Orthogonal least squares over the whole surface (area-weighted, exact per triangle), so the
// plane does not depend on how the scan was oriented.
MeanPlane fit_mean_plane(const TriangleMesh& mesh);

// p' = rotation · p + offset.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + offset; }
  RigidTransform inverse() const;
};

void transform_mesh(TriangleMesh& mesh, const RigidTransform& transform);

struct Leveling {
  RigidTransform transform; // from the input frame to the conditioned one
  MeanPlane plane;          // in the input frame
  double tilt = 0;          // angle between the mean-plane normal and the input's +z, radians
};

// Levels and centres the mesh in place. shear_azimuth (radians) is the shear direction measured
// counter-clockwise about the mean-plane normal from the input's +x projected on the mean plane
// (the input's +y when +x is nearly normal to the plane); it becomes +x.
Leveling level_surface(TriangleMesh& mesh, double shear_azimuth = 0);

// Keeps the part of the surface inside the rectangle, cutting triangles exactly along its
// sides; the surface stays where it was. Throws std::invalid_argument when the rectangle is not
// positive or reaches beyond the surface's extent in plan.
void crop_to_rectangle(TriangleMesh& mesh, const PlanRectangle& rectangle);
// The rectangle |x| <= length/2, |y| <= width/2.
void crop_to_rectangle(TriangleMesh& mesh, double length, double width);

} // namespace rj
