#pragma once
// Scenes from the solver's VTK XML state files: particles are the points, with radius_m and
// any other point arrays, as in ParaView's DEM conventions.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/vtk_xml.hpp"
#include "render/scene.hpp"

namespace rj::render {

struct ParticleColouring {
  // "side" (categorical colours from the point array "side": -1 below the joint, +1 above,
  // 0 neither) or the name of any numeric point array; vector arrays are shown by magnitude.
  std::string by = "side";
  // Value range for the colour map; the array's finite range when absent.
  std::optional<std::pair<double, double>> range;
};

// One value per point: the array itself for one component, the Euclidean norm for more.
std::vector<double> scalar_values(const vtk::DataArray& array);

// Spheres for every point, coloured as asked, with a colour bar titled by the array for scalar
// colourings and a legend of the sides present for "side". Throws std::runtime_error naming the
// array when radius_m or the colouring array is missing or has the wrong size, and for non-positive
// or non-finite radii.
Scene particle_scene(const vtk::PolyData& state, const ParticleColouring& colouring);

} // namespace rj::render
