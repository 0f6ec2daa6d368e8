#pragma once
#include "model/model.hpp"

namespace rj {

// Turns a packed box into an unconfined compression: the side walls go, the z- and z+
// walls become platens closing at the given axial strain per time step (each moves half).
void start_platen_compression(Model& m, double strain_per_step);

// Axial stress (Pa, compression positive) on the top platen of a platen compression.
double platen_stress(const Model& m);

} // namespace rj
