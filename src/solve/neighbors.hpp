#pragma once
#include <cstdint>
#include <vector>

#include "model/model.hpp"

namespace rj {

// Rebuilds the pairs, their blocks and the wall contacts from the current positions,
// carrying every contact's history over; reorders particles in space first when
// model.reorder and reorder_now are set. Recomputes the automatic time step.
void rebuild_neighbors(Model& m, bool reorder_now);

// Whether the lists must be rebuilt: nothing built yet, or one of the particles [begin, end)
// or a wall has moved more than half the skin since the last build.
bool neighbors_stale(const Model& m, uint32_t begin, uint32_t end);

// Rebuilds when nothing is built yet or a particle or wall has moved more than half the
// skin since the last build. Returns whether it rebuilt.
bool update_neighbors(Model& m);

// Marks the neighbour structures stale (after particles, bonds or walls were added or
// radii changed); histories of the current pairs are carried over at the next build.
void invalidate_neighbors(Model& m);

// The skin used when the model leaves it at 0: a fraction of the smallest radius.
double default_skin(const Particles& p);

// Contact histories keyed by particle ids (which survive reordering): what a state file
// stores and what a rebuild carries over.
struct ContactHistory {
  uint64_t key;     // (smaller id << 32) | larger id; for wall contacts (id << 32) | wall
  Vec3 shear_force; // pairs: on the particle of larger id; walls: on the particle
};
std::vector<ContactHistory> pair_histories(const Model& m);
// Those of the pairs whose particle i is one of [i_begin, i_end) (a slab's own pairs).
std::vector<ContactHistory> pair_histories(const Model& m, uint32_t i_begin, uint32_t i_end);
std::vector<ContactHistory> wall_histories(const Model& m);

// rebuild_neighbors with the contact histories given (keyed by ids, in any order) instead of
// the current lists': a model gathered from its slabs (solve/slab.hpp) has no lists of its own.
void rebuild_neighbors(Model& m, bool reorder_now, std::vector<ContactHistory> pair_histories,
                       std::vector<ContactHistory> wall_histories);

// After loading a state: rebuilds exactly the lists of the last build (from the positions
// and wall points recorded at that build and its blocks), with the given histories, and
// leaves the time step and the build step as they were.
void restore_neighbors(Model& m, const std::vector<ContactHistory>& pairs,
                       const std::vector<ContactHistory>& walls);

} // namespace rj
