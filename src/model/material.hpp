#pragma once
// Micro-properties of the bonded-particle material, and the solver settings that go with it.
#include "contact/linear_contact.hpp"
#include "contact/parallel_bond.hpp"
#include "contact/smooth_joint.hpp"
#include "contact/vec.hpp"

namespace rj {

struct Material {
  double density = 2650.0; // kg/m3
  LinearContactProperties contact;
  ParallelBondProperties bond;
  double damping = 0.7;               // local non-viscous damping coefficient alpha
  SmoothJointProperties smooth_joint; // across a joint; its area uses bond.radius_multiplier
};

} // namespace rj
