#pragma once
// Tatone & Grasselli's directional roughness of a triangulated joint. For a shear direction t
// (azimuth α from +x, counter-clockwise seen from +z), a triangle of unit normal n faces the
// shear when the surface rises along t, and its apparent dip is θ* = atan(−(n·t) / n_z).
// A(θ*) is the area fraction (of the whole surface) of facing triangles steeper than θ*; it is
// fitted by A0·((θ*max − θ*)/θ*max)^C, and θ*max/(C+1) is the roughness parameter.
#include <vector>

#include "surface/mesh.hpp"

namespace rj {

struct DirectionalRoughness {
  double azimuth = 0;                 // radians
  double a0 = 0;                      // facing area fraction
  double theta_max = 0;               // steepest apparent dip, radians
  double c = 0;                       // fitted exponent (0 for a surface with no facing slope)
  double theta_max_over_c_plus_1 = 0; // radians
};

// `thresholds` values of θ* evenly spaced in [0, θ*max) enter the least-squares fit of C.
DirectionalRoughness directional_roughness(const TriangleMesh& mesh, double azimuth,
                                           int thresholds = 100);

// Every `step` radians from 0 to 2π (exclusive).
std::vector<DirectionalRoughness> directional_roughness_rose(const TriangleMesh& mesh, double step,
                                                             int thresholds = 100);

} // namespace rj
