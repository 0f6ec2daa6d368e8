#pragma once
// Smooth joint (Mas Ivars et al. 2011; Itasca's smoothjoint): two particles on opposite sides
// of a joint interact along the joint plane of unit normal nj, whatever their centre line.
//   A = pi (lambda min(R1,R2))^2; kn, ks per unit area.
//   Fn = kn A (dn + dilation)       dn the normal overlap of the two walls (geometric)
//   Fs* = Fs - ks A dds             dds the shear displacement increment in the joint plane
// Unbonded: open (no force) when Fn <= 0; slips when |Fs*| > mu Fn: Fs = mu Fn Fs*/|Fs*|.
// The dilation angle psi (roughness below the particle scale) opens the joint by tan(psi)
// times the walls' slide since the joint was inserted: like dn, a measure of the walls, so it
// persists through contacts made and lost. Bonded: carries tension, no dilation; breaks in
// tension when -Fn/A >= sigma_c, in shear when |Fs|/A >= c + (Fn/A) mu, and is unbonded from
// then on. No moment is carried: the force acts through the centres.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "contact/crack.hpp"
#include "contact/energy.hpp"
#include "contact/vec.hpp"

namespace rj {

struct SmoothJointProperties {
  double normal_stiffness = 0.0; // kn (Pa/m)
  double shear_stiffness = 0.0;  // ks (Pa/m)
  double friction = 0.0;         // mu = tan(phi_j)
  double dilation_angle = 0.0;   // psi (rad)
  double tensile_strength = 0.0; // bonded smooth joint: sigma_c (Pa); 0 unbonded
  double shear_strength = 0.0;   // bonded smooth joint: cohesion c (Pa)
};

enum class JointState : uint8_t { open = 0, sticking = 1, sliding = 2, bonded = 3 };
const char* joint_state_name(JointState s);

struct SmoothJoint {
  // An unbonded joint's area grows from zero to A over this fraction of min(R1,R2) of the
  // spheres' overlap, so that joints at the edge of touching do not chatter.
  static constexpr double area_ramp = 0.1;
  // An unbonded joint measures its walls while its spheres are no farther apart than this
  // fraction of min(R1,R2), not only while they touch: each grain carries the surface around
  // it, and between the pairs that touch a packing leaves holes through which the walls would
  // pass unresisted (on a self-affine surface at rmin 0.4 mm the platen rose to 0.76 of rigid
  // walls' height at 1 mm of shear with touching pairs alone, 0.90 with this reach).
  static constexpr double wall_reach = 1.0;

  uint32_t i = 0, j = 0;           // particle indices, i < j (reordered with the particles)
  Vec3 normal = Vec3::UnitZ();     // joint normal, unit, from i's side of the joint to j's
  double normal_force = 0.0;       // N, compression positive
  Vec3 shear_force = Vec3::Zero(); // N, on j, in the joint plane
  double dilation = 0.0;           // m: opening that psi adds, tan(psi) x the walls' slide
  double overlap = 0.0;            // m: normal overlap of the walls at the last update
  // m: a gouge grain's joint acts on the spheres' overlap beyond this depth (solve/cycle.cpp);
  // < 0 until one of its grains is gouge
  double gouge_offset = -1.0;
  // N, on j: the push along the centre line while the area ramps (the solver's, from the
  // energy the ramp adds; recomputed every step, not saved)
  Vec3 edge_force = Vec3::Zero();
  double tensile_strength = 0.0; // Pa, while bonded
  double shear_strength = 0.0;   // Pa (cohesion), while bonded
  bool bonded = false;
  CrackMode broken = CrackMode::none; // how its bond broke, if it had one
  JointState state = JointState::open;

  // The joint plane turns to a new unit normal (from i's side to j's): the shear force turns
  // with it, its magnitude kept.
  void turn_to(const Vec3& n) {
    const double fs = shear_force.norm();
    normal = n;
    if (fs == 0.0) return;
    shear_force -= shear_force.dot(n) * n;
    const double in_plane = shear_force.norm();
    shear_force *= in_plane > 0.0 ? fs / in_plane : 0.0;
  }

  // Advances the joint by one step: overlap is the normal overlap across the joint (m, > 0
  // pressed together), shear the displacement increment of j relative to i in the joint plane
  // (m), area the contact area (m2); the dilation is set beforehand. Returns the force on j
  // (i gets the opposite).
  // With e, adds the joint's strain energy after the step to e; a bond that breaks adds
  // what its springs held beyond what the unbonded joint goes on holding.
  [[gnu::always_inline]] Vec3 update(double overlap, const Vec3& shear, double area,
                                     const SmoothJointProperties& p, ContactEnergy* e = nullptr) {
    const double kn = p.normal_stiffness * area, ks = p.shear_stiffness * area;
    const Vec3 trial = shear_force - ks * shear;
    double bonded_energy = 0.0; // held by a bond that breaks this step
    if (bonded) {
      normal_force = kn * overlap;
      shear_force = trial;
      const CrackMode mode = failure(area, p.friction);
      if (mode == CrackMode::none) {
        state = JointState::bonded;
        if (e) e->strain += strain_energy(kn, ks);
        return normal_force * normal + shear_force;
      }
      bonded = false; // and from this step on the unbonded rules hold
      broken = mode;
      bonded_energy = strain_energy(kn, ks);
    }
    const double fn = kn * (overlap + dilation);
    if (fn <= 0.0) {
      if (e) e->breakage += bonded_energy;
      separate();
      return Vec3::Zero();
    }
    shear_force = trial;
    const double limit = p.friction * fn;
    const double fs = shear_force.norm();
    if (fs > limit) {
      // Slip, except in the step a bond breaks: what the cap takes off then is the bond's.
      if (e && bonded_energy == 0.0) e->slip += limit * (fs - limit) / ks;
      shear_force *= fs > 0.0 ? limit / fs : 0.0;
      state = JointState::sliding;
    } else {
      state = JointState::sticking;
    }
    normal_force = fn;
    if (e) {
      const double held = strain_energy(kn, ks);
      e->strain += held;
      if (bonded_energy > 0.0) e->breakage += std::max(0.0, bonded_energy - held);
    }
    return normal_force * normal + shear_force;
  }

  // Strain energy of the joint's springs of stiffness kn and ks (N/m).
  double strain_energy(double kn, double ks) const {
    return spring_energy(normal_force * normal_force, kn) +
           spring_energy(shear_force.squaredNorm(), ks);
  }

  // The mode in which the bonded state breaks, or none.
  CrackMode failure(double area, double friction) const {
    if (-normal_force >= tensile_strength * area) return CrackMode::tension;
    if (shear_force.norm() >= shear_strength * area + normal_force * friction)
      return CrackMode::shear;
    return CrackMode::none;
  }

  // The particles no longer touch: an unbonded joint forgets its forces.
  void separate() {
    normal_force = 0.0;
    shear_force.setZero();
    edge_force.setZero();
    state = JointState::open;
  }

  // Exchanges the roles of i and j: the normal and the force on j reverse.
  void swap_ends() {
    std::swap(i, j);
    normal = -normal;
    shear_force = -shear_force;
  }
};

inline const char* joint_state_name(JointState s) {
  switch (s) {
  case JointState::open:
    return "open";
  case JointState::sticking:
    return "sticking";
  case JointState::sliding:
    return "sliding";
  case JointState::bonded:
    return "bonded";
  }
  return "?";
}

} // namespace rj
