#pragma once
// Four bonded sphere pairs advanced at once, one pair per lane of a 4-wide vector: the sphere
// kinematics (contact/kinematics.hpp), the linear contact (contact/linear_contact.hpp) and the
// parallel bond (contact/parallel_bond.hpp) of an intact bond, written lane by lane as the same
// operations in the same order as those scalar models, so each lane rounds exactly as the scalar
// update of its pair does (tests/test_bonded_pair_lanes.cpp compares them bit for bit). Products
// must not be contracted into FMA here, as in the scalar models: the translation units that use
// this header are compiled with -ffp-contract=off.
//
// The vectors are GCC's vector extensions, so each clone of the solver's hot loop
// (solve/instruction_sets.hpp) compiles them for its own instruction set: four doubles in one
// AVX2 register, or two SSE2 registers in the baseline. The functions are inlined into the loop
// that calls them, so no vector crosses a call between code of the two sets: the files that
// include this one are compiled with -Wno-psabi, which silences GCC's note on that ABI.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "contact/linear_contact.hpp"
#include "contact/parallel_bond.hpp"
#include "contact/vec.hpp"

namespace rj::lanes {

constexpr int width = 4;
using Lane = double __attribute__((vector_size(32)));
using Mask = int64_t __attribute__((vector_size(32))); // all ones where true

struct Lane3 {
  Lane x, y, z;
};
inline Lane3 operator+(const Lane3& a, const Lane3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Lane3 operator-(const Lane3& a, const Lane3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Lane3 operator*(const Lane& s, const Lane3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
// The sums in Eigen's order for a 3-vector: (x + y) + z.
inline Lane dot(const Lane3& a, const Lane3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Lane squared_norm(const Lane3& a) {
  return dot(a, a);
}
inline Lane select(const Mask& m, const Lane& yes, const Lane& no) {
  return m ? yes : no;
}
inline Lane3 select(const Mask& m, const Lane3& yes, const Lane3& no) {
  return {m ? yes.x : no.x, m ? yes.y : no.y, m ? yes.z : no.z};
}
inline Lane sqrt(const Lane& a) {
  Lane out;
  for (int l = 0; l < width; ++l) out[l] = std::sqrt(a[l]);
  return out;
}
// std::min(a, b): b where b < a, else a.
inline Lane min(const Lane& a, const Lane& b) {
  return b < a ? b : a;
}
inline Lane abs(const Lane& a) {
  Lane out;
  for (int l = 0; l < width; ++l) out[l] = std::abs(a[l]);
  return out;
}
inline Lane splat(double s) {
  return Lane{s, s, s, s};
}
inline void put(Lane3& to, int l, const Vec3& v) {
  to.x[l] = v.x();
  to.y[l] = v.y();
  to.z[l] = v.z();
}
inline Vec3 get(const Lane3& from, int l) {
  return Vec3(from.x[l], from.y[l], from.z[l]);
}

// ContactKinematics, lane by lane.
struct Kinematics {
  Lane3 normal, turn, velocity, spin;
  Lane gap, arm_i, arm_j;

  Lane normal_increment(const Lane& dt) const { return dot(velocity, normal) * dt; }
  Lane3 shear_increment(const Lane& dt) const {
    const Lane vn = velocity.x * normal.x + velocity.y * normal.y + velocity.z * normal.z;
    return {(velocity.x - vn * normal.x) * dt, (velocity.y - vn * normal.y) * dt,
            (velocity.z - vn * normal.z) * dt};
  }
  Lane3 normal_cross(const Lane3& f) const {
    return {normal.y * f.z - normal.z * f.y, normal.z * f.x - normal.x * f.z,
            normal.x * f.y - normal.y * f.x};
  }
  Lane3 rotate_with_plane(const Lane3& a) const {
    const Lane bx = a.x + turn.y * a.z - turn.z * a.y;
    const Lane by = a.y + turn.z * a.x - turn.x * a.z;
    const Lane bz = a.z + turn.x * a.y - turn.y * a.x;
    const Lane d = bx * normal.x + by * normal.y + bz * normal.z;
    return {bx - d * normal.x, by - d * normal.y, bz - d * normal.z};
  }
};

inline Kinematics sphere_kinematics(const Lane3& xi, const Lane& ri, const Lane3& vi,
                                    const Lane3& wi, const Lane3& xj, const Lane& rj,
                                    const Lane3& vj, const Lane3& wj, const Lane& dt) {
  Kinematics k;
  const Lane3 d = xj - xi;
  const Lane dist = sqrt(squared_norm(d));
  const Lane inv_dist = 1.0 / dist;
  const Lane nx = d.x * inv_dist, ny = d.y * inv_dist, nz = d.z * inv_dist;
  k.normal = {nx, ny, nz};
  k.gap = dist - ri - rj;
  const Lane ai = ri + 0.5 * k.gap, aj = dist - ai;
  k.arm_i = ai;
  k.arm_j = aj;
  const Lane wx = -aj * wj.x - ai * wi.x, wy = -aj * wj.y - ai * wi.y, wz = -aj * wj.z - ai * wi.z;
  const Lane dvx = vj.x - vi.x, dvy = vj.y - vi.y, dvz = vj.z - vi.z;
  k.velocity = {dvx + wy * nz - wz * ny, dvy + wz * nx - wx * nz, dvz + wx * ny - wy * nx};
  k.spin = wj - wi;
  const Lane spin_n = 0.5 * ((wi.x + wj.x) * nx + (wi.y + wj.y) * ny + (wi.z + wj.z) * nz);
  const Lane c = dt * inv_dist, e = dt * spin_n;
  k.turn = {(ny * dvz - nz * dvy) * c + e * nx, (nz * dvx - nx * dvz) * c + e * ny,
            (nx * dvy - ny * dvx) * c + e * nz};
  return k;
}

// LinearContact::update without the energy: the force on j; shear_force is the contact's.
inline Lane3 linear_contact(const Kinematics& k, const Lane& kn, const Lane& ks, double friction,
                            const Lane& dt, Lane3& shear_force) {
  const Lane overlap = -k.gap;
  const Mask touching = overlap > 0.0;
  const Lane fn = kn * overlap;
  const Lane3 inc = k.shear_increment(dt);
  const Lane3 rotated = k.rotate_with_plane(shear_force);
  Lane3 shear = {rotated.x - ks * inc.x, rotated.y - ks * inc.y, rotated.z - ks * inc.z};
  const Lane limit = friction * fn;
  const Lane fs2 = squared_norm(shear);
  const Lane scale = limit / sqrt(fs2);
  const Mask slipping = fs2 > limit * limit;
  shear = select(slipping, Lane3{shear.x * scale, shear.y * scale, shear.z * scale}, shear);
  const Lane zero = splat(0.0);
  const Lane3 none = {zero, zero, zero};
  shear = select(touching & (limit > 0.0), shear, none); // frictionless: nothing to scale
  shear_force = shear;
  const Lane3 force = {fn * k.normal.x + shear.x, fn * k.normal.y + shear.y,
                       fn * k.normal.z + shear.z};
  return select(touching, force, none);
}

// The state of four intact parallel bonds (ParallelBond's fields).
struct BondState {
  Lane normal_force, twist_moment;
  Lane3 shear_force, bending_moment;
  Lane tensile_strength, shear_strength;
};

// BondSection, lane by lane.
struct Section {
  Lane radius, area, inertia, polar, kn, ks;
  Section(double radius_multiplier, double modulus, const Lane& rmin, const Lane& inv_rsum,
          double inv_ratio) {
    radius = radius_multiplier * rmin;
    const Lane r2 = radius * radius;
    area = std::numbers::pi * r2;
    inertia = 0.25 * std::numbers::pi * r2 * r2;
    polar = 2.0 * inertia;
    kn = modulus * inv_rsum;
    ks = kn * inv_ratio;
  }
};

struct BondLoad {
  Lane3 force, moment; // on j (zero where the bond broke)
  Mask tension, shear; // where the bond broke this step, and how
};

// ParallelBond::update of intact bonds without the energy: broken bonds come back with their
// state zeroed and the lanes of their mode set.
inline BondLoad parallel_bond(const Kinematics& k, const Section& s, double tan_friction,
                              bool coulomb, const Lane& dt, BondState& b) {
  b.shear_force = k.rotate_with_plane(b.shear_force);
  b.bending_moment = k.rotate_with_plane(b.bending_moment);
  b.normal_force = b.normal_force + s.kn * s.area * k.normal_increment(dt);
  const Lane3 inc = k.shear_increment(dt);
  const Lane ks_area = s.ks * s.area;
  b.shear_force = {b.shear_force.x - ks_area * inc.x, b.shear_force.y - ks_area * inc.y,
                   b.shear_force.z - ks_area * inc.z};
  const Lane3 dtheta = {k.spin.x * dt, k.spin.y * dt, k.spin.z * dt};
  const Lane dtheta_t = dot(dtheta, k.normal);
  b.twist_moment = b.twist_moment - s.ks * s.polar * dtheta_t;
  const Lane kn_inertia = s.kn * s.inertia;
  b.bending_moment = {b.bending_moment.x - kn_inertia * (dtheta.x - dtheta_t * k.normal.x),
                      b.bending_moment.y - kn_inertia * (dtheta.y - dtheta_t * k.normal.y),
                      b.bending_moment.z - kn_inertia * (dtheta.z - dtheta_t * k.normal.z)};

  // ParallelBond::failure
  BondLoad out;
  const Lane tension_margin = s.radius * (b.tensile_strength * s.area - b.normal_force);
  out.tension = (tension_margin <= 0.0) |
                (16.0 * squared_norm(b.bending_moment) >= tension_margin * tension_margin);
  const Lane shear_limit_area = coulomb ? b.shear_strength * s.area - b.normal_force * tan_friction
                                        : b.shear_strength * s.area;
  const Lane shear_margin = s.radius * shear_limit_area - 2.0 * abs(b.twist_moment);
  out.shear = ~out.tension &
              ((shear_margin <= 0.0) |
               (s.radius * s.radius * squared_norm(b.shear_force) >= shear_margin * shear_margin));
  const Mask intact = ~(out.tension | out.shear);
  const Lane zero = splat(0.0);
  const Lane3 none = {zero, zero, zero};
  b.normal_force = select(intact, b.normal_force, zero);
  b.twist_moment = select(intact, b.twist_moment, zero);
  b.shear_force = select(intact, b.shear_force, none);
  b.bending_moment = select(intact, b.bending_moment, none);
  const Lane3 force = {-b.normal_force * k.normal.x + b.shear_force.x,
                       -b.normal_force * k.normal.y + b.shear_force.y,
                       -b.normal_force * k.normal.z + b.shear_force.z};
  const Lane3 moment = {b.twist_moment * k.normal.x + b.bending_moment.x,
                        b.twist_moment * k.normal.y + b.bending_moment.y,
                        b.twist_moment * k.normal.z + b.bending_moment.z};
  out.force = select(intact, force, none);
  out.moment = select(intact, moment, none);
  return out;
}

// Four bonded pairs as the caller gathered them.
struct BondedPairs {
  Lane3 xi, vi, wi, xj, vj, wj;
  Lane ri, rj;
  Lane3 contact_shear; // the contacts' shear forces, advanced by the step
  BondState bond;      // the bonds' state, advanced by the step
};

struct BondedPairsStep {
  Kinematics k;
  Lane3 force;   // on j: the contact's and the bond's
  BondLoad load; // the bond's, with its moment on j and where it broke
};

// The solver's update of an intact bonded pair: the kinematics, then the linear contact (kn
// from min(R1,R2) and 1/(R1+R2)), then the parallel bond, lane by lane.
inline BondedPairsStep advance(BondedPairs& p, const LinearContactProperties& contact,
                               double contact_inv_ratio, const ParallelBondProperties& bond,
                               double bond_inv_ratio, double tan_bond_friction, double dt) {
  BondedPairsStep out;
  const Lane step = splat(dt);
  out.k = sphere_kinematics(p.xi, p.ri, p.vi, p.wi, p.xj, p.rj, p.vj, p.wj, step);
  const Lane inv_rsum = 1.0 / (p.ri + p.rj), rmin = min(p.ri, p.rj);
  const Lane kn = std::numbers::pi * rmin * rmin * contact.modulus * inv_rsum;
  const Lane3 contact_force =
      linear_contact(out.k, kn, kn * contact_inv_ratio, contact.friction, step, p.contact_shear);
  const Section section(bond.radius_multiplier, bond.modulus, rmin, inv_rsum, bond_inv_ratio);
  out.load = parallel_bond(out.k, section, tan_bond_friction, bond.coulomb, step, p.bond);
  out.force = contact_force + out.load.force;
  return out;
}

} // namespace rj::lanes
