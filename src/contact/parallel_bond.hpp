#pragma once
// Potyondy & Cundall (2004) parallel bond: a disc of cement of radius Rb = lambda min(R1,R2)
// glued across the contact, acting in parallel with the linear contact.
//   Ab = pi Rb^2, Ib = pi Rb^4/4, Jb = pi Rb^4/2, knb = Eb/(R1+R2), ksb = knb/kappab.
//   dFn = knb Ab ddn, dFs = -ksb Ab dds, dMt = -ksb Jb dthetat, dMb = -knb Ib dthetab
//   sigma = Fn/Ab + |Mb| Rb/Ib (tension positive), tau = |Fs|/Ab + |Mt| Rb/Jb
// It breaks in tension when sigma >= sigma_c, else in shear when tau >= tau_c, where
// tau_c is either a strength of its own or c - (Fn/Ab) tan(phi) (Coulomb).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "contact/crack.hpp"
#include "contact/energy.hpp"
#include "contact/kinematics.hpp"

namespace rj {

struct ParallelBondProperties {
  double radius_multiplier = 1.0;               // lambda
  double modulus = 0.0;                         // Eb (Pa)
  double stiffness_ratio = 1.0;                 // kappab = knb/ksb
  double tensile_mean = 0.0, tensile_std = 0.0; // sigma_c (Pa)
  double shear_mean = 0.0, shear_std = 0.0;     // tau_c, or the cohesion c when coulomb (Pa)
  bool coulomb = false;        // shear strength c - sigma tan(phi) instead of tau_c
  double friction_angle = 0.0; // phi (rad), with coulomb
};

// Section and stiffness of one bond, derived from its particles' radii.
struct BondSection {
  double radius, area, inertia, polar, kn, ks;
  BondSection(const ParallelBondProperties& p, double ri, double rj)
      : BondSection(p, ri, rj, 1.0 / (ri + rj), 1.0 / p.stiffness_ratio) {}
  // With 1/(ri + rj) and 1/kappab already known (the solver's inner loop has them).
  BondSection(const ParallelBondProperties& p, double ri, double rj, double inv_rsum,
              double inv_ratio) {
    radius = p.radius_multiplier * std::min(ri, rj);
    const double r2 = radius * radius;
    area = std::numbers::pi * r2;
    inertia = 0.25 * std::numbers::pi * r2 * r2;
    polar = 2.0 * inertia;
    kn = p.modulus * inv_rsum;
    ks = kn * inv_ratio;
  }
};

struct ParallelBond {
  uint32_t i = 0, j = 0;              // particle indices (reordered with the particles)
  double normal_force = 0.0;          // N, tension positive
  double twist_moment = 0.0;          // N m, about the normal, on j
  Vec3 shear_force = Vec3::Zero();    // N, on j
  Vec3 bending_moment = Vec3::Zero(); // N m, on j
  double tensile_strength = 0.0;      // Pa, drawn for this bond
  double shear_strength = 0.0;        // Pa (tau_c, or cohesion c when coulomb)
  CrackMode broken = CrackMode::none;

  bool intact() const { return broken == CrackMode::none; }

  struct Load {
    Vec3 force;  // on j (i gets the opposite)
    Vec3 moment; // on j, besides the moment of the force (i gets the opposite)
  };

  // The mode in which the current state breaks the bond, or none. The edge-stress criteria
  // sigma >= sigma_c and tau >= tau_c (or c - (Fn/A) tan phi) are multiplied through by the
  // area and the radius (A/I = 4/R^2, A/J = 2/R^2) and squared where both sides are
  // positive: no division and no square root in the solver's hot loop, the same decisions.
  CrackMode failure(const ParallelBondProperties& p, const BondSection& s) const {
    const double tension_margin = s.radius * (tensile_strength * s.area - normal_force);
    if (tension_margin <= 0.0 ||
        16.0 * bending_moment.squaredNorm() >= tension_margin * tension_margin)
      return CrackMode::tension;
    const double shear_limit_area =
        p.coulomb ? shear_strength * s.area - normal_force * std::tan(p.friction_angle)
                  : shear_strength * s.area;
    const double shear_margin = s.radius * shear_limit_area - 2.0 * std::abs(twist_moment);
    if (shear_margin <= 0.0 ||
        s.radius * s.radius * shear_force.squaredNorm() >= shear_margin * shear_margin)
      return CrackMode::shear;
    return CrackMode::none;
  }

  // Strain energy of the cement: Fn^2/(2 knb Ab) + |Fs|^2/(2 ksb Ab) + Mt^2/(2 ksb Jb)
  // + |Mb|^2/(2 knb Ib).
  double strain_energy(const BondSection& s) const {
    return spring_energy(normal_force * normal_force, s.kn * s.area) +
           spring_energy(shear_force.squaredNorm(), s.ks * s.area) +
           spring_energy(twist_moment * twist_moment, s.ks * s.polar) +
           spring_energy(bending_moment.squaredNorm(), s.kn * s.inertia);
  }

  // Advances the bond by one step. When it breaks, its forces vanish, broken names the mode,
  // and the returned load is zero. With e, adds the cement's strain energy after the step,
  // or, when it broke, the energy it held, to e.
  [[gnu::always_inline]] Load update(const ContactKinematics& k, const BondSection& s,
                                     const ParallelBondProperties& p, double dt,
                                     ContactEnergy* e = nullptr) {
    shear_force = k.rotate_with_plane(shear_force);
    bending_moment = k.rotate_with_plane(bending_moment);
    normal_force += s.kn * s.area * k.normal_increment(dt);
    shear_force -= s.ks * s.area * k.shear_increment(dt);
    const Vec3 dtheta = k.spin * dt;
    const double dtheta_t = dtheta.dot(k.normal);
    twist_moment -= s.ks * s.polar * dtheta_t;
    bending_moment -= s.kn * s.inertia * (dtheta - dtheta_t * k.normal);

    const CrackMode mode = failure(p, s);
    if (e) (mode == CrackMode::none ? e->strain : e->breakage) += strain_energy(s);
    if (mode != CrackMode::none) break_as(mode);
    if (!intact()) return {Vec3::Zero(), Vec3::Zero()};
    return {-normal_force * k.normal + shear_force, twist_moment * k.normal + bending_moment};
  }

  void break_as(CrackMode mode) {
    broken = mode;
    normal_force = twist_moment = 0.0;
    shear_force.setZero();
    bending_moment.setZero();
  }

  // Exchanges the roles of i and j: the stored loads are those on j, so they change sign,
  // except the normal force and the twist about the (now reversed) normal.
  void swap_ends() {
    std::swap(i, j);
    shear_force = -shear_force;
    bending_moment = -bending_moment;
  }
};

} // namespace rj
