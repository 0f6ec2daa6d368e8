#pragma once
// A joint in a shear box must be a height field over its mean plane. Where the surface folds
// over itself (several heights over one point) only the upper envelope can be kept.
#include <cstddef>

#include "surface/mesh.hpp"

namespace rj {

struct Overhang {
  double area_m2 = 0;        // plan area of the downward-facing triangles: where heights repeat
  double plan_area_m2 = 0;   // the surface's footprint (upward minus downward plan area)
  double fraction = 0;       // area_m2 / plan_area_m2
  size_t triangles = 0;      // downward-facing triangles
  size_t hidden_removed = 0; // upward-facing triangles found beneath the envelope and removed
};

// Measures without changing the mesh (the mesh must be levelled: mean plane z = 0).
Overhang measure_overhang(const TriangleMesh& mesh);

// Measures, then throws std::invalid_argument quoting the percentage when the overhanging
// area exceeds max_fraction of the footprint; otherwise removes the downward-facing triangles
// and those lying beneath the remaining surface, leaving the upper envelope.
Overhang keep_upper_envelope(TriangleMesh& mesh, double max_fraction = 0.01);

} // namespace rj
