#pragma once
// The calculation cycle: neighbour update, contact and bond updates, wall servos, and
// the integration of the particles' motion (velocity Verlet with local damping).
#include <cstdint>

#include "model/model.hpp"

namespace rj {

// One time step.
void step(Model& m);

// n time steps.
void cycle(Model& m, int64_t n);

} // namespace rj
