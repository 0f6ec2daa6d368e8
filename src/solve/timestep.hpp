#pragma once
#include "model/model.hpp"

namespace rj {

// Critical time step: min over particles of sqrt(m/k_trans) and sqrt(I/k_rot), k the sum of
// the stiffnesses of everything that may act on the particle before the next neighbour-list
// build (every neighbour pair as if touching, every intact bond, every nearby wall).
// Infinite when nothing can touch anything.
double critical_timestep(const Model& m);

// The step of a contact of each particle with a same-size sphere: what the automatic step
// uses while nothing touches yet, so that a first contact is resolved.
double unconstrained_timestep(const Model& m);

// safety x the critical step (or the unconstrained one when that is infinite).
double automatic_timestep(const Model& m);

// Sets a user time step (s); throws std::invalid_argument when it exceeds the critical step.
void set_timestep(Model& m, double dt);

// Density scaling for quasi-static runs: raises each particle's inertial mass and inertia so
// that its own critical step is at least dt/safety (gravity keeps the true mass).
void scale_density(Model& m, double dt);

} // namespace rj
