#pragma once
// The joint surface placed in a specimen: which side of it a particle lies on, how far, and
// the joint normal a smooth joint between two particles takes.
#include <memory>

#include "contact/vec.hpp"
#include "surface/locator.hpp"
#include "surface/mesh.hpp"

namespace rj {

struct JointSurface {
  TriangleMesh mesh; // model coordinates (m)
  SurfaceLocator locator;

  explicit JointSurface(TriangleMesh placed);
  JointSurface(const JointSurface&) = delete; // the locator refers to this mesh
  JointSurface& operator=(const JointSurface&) = delete;

  // +1 above the surface (the upper block), -1 below.
  int side(const Vec3& p) const;
  // Distance from the plane of the triangle above or below p (m, >= 0). Points beyond the
  // surface's footprint take the nearest edge's triangle.
  double distance(const Vec3& p) const;
  // The upward unit normal of the triangle the segment from a point of the lower block to one
  // of the upper block crosses; where it crosses none, that of the triangle under the
  // segment's midpoint.
  Vec3 normal_between(const Vec3& lower, const Vec3& upper) const;

  // The surface over the plan position of p: its height and its triangle's upward unit
  // normal. Points beyond the footprint take the nearest edge's triangle; over a hole the
  // height is NaN (called inside the parallel contact loop, so it does not throw).
  struct Point {
    double z;
    Vec3 normal;
  };
  Point at(const Vec3& p) const noexcept;
  // The same, starting from the triangle an earlier query nearby found (SurfaceLocator::under).
  Point at(const Vec3& p, uint32_t& hint) const noexcept;

private:
  // (x, y) moved inside the footprint, so that every query finds a triangle.
  Vec3 clamp_to_footprint(const Vec3& p) const;
  Bounds bounds_;
};

} // namespace rj
