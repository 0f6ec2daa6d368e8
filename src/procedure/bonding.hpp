#pragma once
#include <cstddef>

#include "model/model.hpp"

namespace rj {

// Installs a parallel bond between every pair of particles whose surfaces are closer than
// gap_tolerance (m) and that are not bonded yet, with strengths drawn from the material's
// distributions keyed by the particles' ids and the model's seed. Returns how many it made.
size_t install_bonds(Model& m, double gap_tolerance);

// Bonds per particle x 2 (each bond counts at both ends), over particles that are not fixed.
double bond_coordination(const Model& m);

} // namespace rj
