#pragma once
// Scenes from the solver's VTK XML files, following ParaView's DEM conventions: particles are
// points with vertex cells and a radius_m array; surfaces (the joint, walls) are polygons;
// interactions (bonds, contacts) are line cells.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/vtk_xml.hpp"
#include "render/scene.hpp"

namespace rj::render {

struct StateColouring {
  // "side": categorical colours from the point array "side" (-1 below the joint, +1 above,
  // 0 neither), with a legend; "none": one plain colour; otherwise the name of a numeric array,
  // shown through the sequential map with a colour bar titled by the name. Particles take a
  // point array; polygons and lines take a cell array of that name, or else the mean of the
  // point array over their points. Vector arrays are shown by magnitude.
  std::string by = "side";
  // Value range for the colour map; the finite range of the values drawn when absent.
  std::optional<std::pair<double, double>> range;
};

// One value per tuple: the array itself for one component, the Euclidean norm for more.
std::vector<double> scalar_values(const vtk::DataArray& array);

// Spheres for the points when the file has a radius_m point array, a mesh for its polygons
// and segments for its lines. Throws std::runtime_error naming the array when the colouring
// array is missing or has the wrong size, for non-positive or non-finite radii, for cell
// indices out of range, and when the file has nothing to draw.
Scene state_scene(const vtk::PolyData& state, const StateColouring& colouring);

} // namespace rj::render
