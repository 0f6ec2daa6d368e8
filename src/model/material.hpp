#pragma once
// Micro-properties of the bonded-particle material, and the solver settings that go with it.
#include "contact/linear_contact.hpp"
#include "contact/parallel_bond.hpp"
#include "model/vec.hpp"

namespace rj {

// Smooth-joint contacts that replace the ordinary ones across a joint plane (stiffness per
// unit contact area, as PFC's smoothjoint), used by the joint procedures.
struct SmoothJointProperties {
  double normal_stiffness = 0.0; // kn (Pa/m)
  double shear_stiffness = 0.0;  // ks (Pa/m)
  double friction = 0.0;         // mu = tan(phi_j)
  double dilation_angle = 0.0;   // psi (rad)
  double tensile_strength = 0.0; // bonded smooth joint: sigma_c (Pa); 0 unbonded
  double shear_strength = 0.0;   // bonded smooth joint: cohesion c (Pa)
};

struct Material {
  double density = 2650.0; // kg/m3
  LinearContactProperties contact;
  ParallelBondProperties bond;
  double damping = 0.7; // local non-viscous damping coefficient alpha
  SmoothJointProperties smooth_joint;
};

} // namespace rj
