#pragma once
// The calculation cycle: neighbour update, contact and bond updates, wall servos, and
// the integration of the particles' motion (velocity Verlet with local damping).
#include <cstdint>
#include <functional>

#include "model/model.hpp"

namespace rj {

// One time step.
void step(Model& m);

// One time step of a model that is one slab of a larger one (solve/slab.hpp), its neighbour
// lists already current: wall_sums sets each wall's force, contact stiffness, contact speed
// and contact count from the wall contacts of every slab, in the larger model's order, before
// the servos act. No energy budget.
using WallSums = std::function<void(Model&)>;
void step_as_slab(Model& m, const WallSums& wall_sums);

// n time steps.
void cycle(Model& m, int64_t n);

} // namespace rj
