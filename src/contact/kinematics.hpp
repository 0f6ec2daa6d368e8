#pragma once
// The relative motion of two bodies at their contact point during one time step: what every
// contact model's force-displacement update consumes.
#include <cmath>

#include "model/vec.hpp"

namespace rj {

struct ContactKinematics {
  Vec3 normal;      // unit, from body i to body j
  Vec3 turn;        // rotation of the contact plane over the step (rad): the turn of the
                    // normal plus the pair's mean spin about it
  double gap;       // distance between surfaces: negative when they overlap (m)
  Vec3 point;       // contact point, mid-way across the gap or overlap (m)
  Vec3 arm_i, arm_j; // from each centre to the contact point (m)
  Vec3 velocity;    // velocity of j relative to i at the contact point (m/s)
  Vec3 spin;        // angular velocity of j relative to i (rad/s)

  double overlap() const { return -gap; }
  // Relative displacement increments over the step dt.
  double normal_increment(double dt) const { return velocity.dot(normal) * dt; }
  Vec3 shear_increment(double dt) const {
    return (velocity - velocity.dot(normal) * normal) * dt;
  }
  // Carries a vector stored in the old contact plane into the new one.
  Vec3 rotate_with_plane(const Vec3& a) const {
    Vec3 b = a + turn.cross(a);
    b -= b.dot(normal) * normal;
    return b;
  }
};

// Two spheres (centre, radius, velocity, spin) during a step of length dt.
inline ContactKinematics sphere_kinematics(const Vec3& xi, double ri, const Vec3& vi,
                                           const Vec3& wi, const Vec3& xj, double rj,
                                           const Vec3& vj, const Vec3& wj, double dt) {
  ContactKinematics k;
  const Vec3 d = xj - xi;
  const double dist = d.norm();
  const double inv_dist = 1.0 / dist;
  k.normal = d * inv_dist;
  k.gap = dist - ri - rj;
  k.arm_i = (ri + 0.5 * k.gap) * k.normal;
  k.point = xi + k.arm_i;
  k.arm_j = k.point - xj;
  k.velocity = (vj + wj.cross(k.arm_j)) - (vi + wi.cross(k.arm_i));
  k.spin = wj - wi;
  // The centres moved by the current velocities during the last step, so the normal turned
  // by n x (vj - vi) dt / d (first order), without storing the old normal.
  k.turn = (k.normal.cross(vj - vi) * inv_dist + 0.5 * (wi + wj).dot(k.normal) * k.normal) * dt;
  return k;
}

} // namespace rj
