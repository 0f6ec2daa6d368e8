#pragma once
// The relative motion of two bodies at their contact point during one time step: what every
// contact model's force-displacement update consumes.
#include <cmath>

#include "contact/vec.hpp"

namespace rj {

struct ContactKinematics {
  Vec3 normal;      // unit, from body i to body j
  Vec3 turn;        // rotation of the contact plane over the step (rad): the turn of the
                    // normal plus the pair's mean spin about it
  double gap;       // distance between surfaces: negative when they overlap (m)
  // The contact point lies mid-way across the gap or overlap, on the centre line: at
  // xi + arm_i normal and xj - arm_j normal (m).
  double arm_i, arm_j;
  Vec3 velocity;    // velocity of j relative to i at the contact point (m/s)
  Vec3 spin;        // angular velocity of j relative to i (rad/s)

  double overlap() const { return -gap; }
  // Relative displacement increments over the step dt.
  double normal_increment(double dt) const { return velocity.dot(normal) * dt; }
  Vec3 shear_increment(double dt) const {
    const double vn = velocity.x() * normal.x() + velocity.y() * normal.y() + velocity.z() * normal.z();
    return Vec3((velocity.x() - vn * normal.x()) * dt, (velocity.y() - vn * normal.y()) * dt,
                (velocity.z() - vn * normal.z()) * dt);
  }
  Vec3 point_from_i(const Vec3& xi) const { return xi + arm_i * normal; }
  // Moments of a force F on j (and -F on i) about the two centres: -arm_j n x F on j and
  // -arm_i n x F on i.
  Vec3 normal_cross(const Vec3& f) const {
    return Vec3(normal.y() * f.z() - normal.z() * f.y(), normal.z() * f.x() - normal.x() * f.z(),
                normal.x() * f.y() - normal.y() * f.x());
  }
  // Carries a vector stored in the old contact plane into the new one.
  // Written out in scalars: GCC's code for the Eigen expression stalls on store forwarding.
  Vec3 rotate_with_plane(const Vec3& a) const {
    const double bx = a.x() + turn.y() * a.z() - turn.z() * a.y();
    const double by = a.y() + turn.z() * a.x() - turn.x() * a.z();
    const double bz = a.z() + turn.x() * a.y() - turn.y() * a.x();
    const double d = bx * normal.x() + by * normal.y() + bz * normal.z();
    return Vec3(bx - d * normal.x(), by - d * normal.y(), bz - d * normal.z());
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
  const double nx = d.x() * inv_dist, ny = d.y() * inv_dist, nz = d.z() * inv_dist;
  k.normal = Vec3(nx, ny, nz);
  k.gap = dist - ri - rj;
  const double ai = ri + 0.5 * k.gap, aj = dist - ai;
  k.arm_i = ai;
  k.arm_j = aj;
  // Velocity of j relative to i at the contact point: (vj + wj x arm_j) - (vi + wi x arm_i),
  // with arm_i = ai n and arm_j = -aj n. (Scalars: GCC's code for the Eigen expression
  // stalls on store forwarding.)
  const double wx = -aj * wj.x() - ai * wi.x(), wy = -aj * wj.y() - ai * wi.y(),
               wz = -aj * wj.z() - ai * wi.z(); // (w x n) summed with the arms' lengths
  const double dvx = vj.x() - vi.x(), dvy = vj.y() - vi.y(), dvz = vj.z() - vi.z();
  k.velocity = Vec3(dvx + wy * nz - wz * ny, dvy + wz * nx - wx * nz, dvz + wx * ny - wy * nx);
  k.spin = wj - wi;
  // The centres moved by the current velocities during the last step, so the normal turned
  // by n x (vj - vi) dt / d (first order), without storing the old normal; the contact
  // plane also spins with the pair's mean spin about the normal.
  const double spin_n = 0.5 * ((wi.x() + wj.x()) * nx + (wi.y() + wj.y()) * ny + (wi.z() + wj.z()) * nz);
  const double c = dt * inv_dist, e = dt * spin_n;
  k.turn = Vec3((ny * dvz - nz * dvy) * c + e * nx, (nz * dvx - nx * dvz) * c + e * ny,
                (nx * dvy - ny * dvx) * c + e * nz);
  return k;
}

} // namespace rj
