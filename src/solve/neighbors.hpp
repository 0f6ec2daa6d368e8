#pragma once
#include "model/model.hpp"

namespace rj {

// Rebuilds the pairs, their colours and the wall contacts from the current positions,
// carrying every contact's history over; reorders particles in space first when
// model.reorder (and reorder_now) is set. Recomputes the automatic time step.
void rebuild_neighbors(Model& m, bool reorder_now);

// Rebuilds when nothing is built yet or a particle has moved more than half the skin since
// the last build. Returns whether it rebuilt.
bool update_neighbors(Model& m);

// Drops the neighbour structures (after particles, bonds or walls were added or removed);
// histories of the current pairs are kept and carried over at the next build.
void invalidate_neighbors(Model& m);

// The skin used when the model leaves it at 0: a fraction of the smallest radius.
double default_skin(const Particles& p);

} // namespace rj
