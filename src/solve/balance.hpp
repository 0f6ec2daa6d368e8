#pragma once
#include "model/model.hpp"

namespace rj {

// Mean unbalanced force over the free particles divided by the mean force of the touching
// contacts and intact bonds (PFC's equilibrium ratio); 0 with no contacts.
double unbalanced_force_ratio(const Model& m);

// Number of touching contacts (ball-ball overlap or ball-wall) of each particle, plus
// intact bonds when count_bonds.
std::vector<int> contact_counts(const Model& m, bool count_bonds);

// Sum of the particles' volumes (m3).
double solid_volume(const Particles& p);

} // namespace rj
