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
  //
  // For model states (rj::save_model's field arrays), also:
  //   "displacement"  particles by |displacement_m|
  //   "damage"        particles by broken-bond count: the cracks whose crack_particle_ids
  //                   name the particle's id (range from 0)
  //   "cracks"        cracks only, as discs of radius crack_size_m across crack_normal,
  //                   coloured by crack_mode (legend); the joint surface, if any, translucent
  //   "joint-state"   smooth joints only, as short cylinders across smooth_joint_normal at the
  //                   contact point between the two centres, coloured by smooth_joint_state
  //                   (legend: bonded, sticking, sliding, open)
  //   "joint-damage"  the joint surface only, each triangle by its cracks per m2
  //                   (crack_counts; range from 0)
  //   "lower-wall-damage", "upper-wall-damage"  one wall's own surface by the cracks of its
  //                   particles per m2, at their bonds' places at insertion (joint/damage.hpp)
  //   "joint-contact" the joint surface only, each triangle by its contact state
  //                   (joint/contact_map; legend: in contact, not, not shared)
  // Those that hide the particles keep their extent as the scene's frame.
  std::string by = "side";
  // Value range for the colour map; the finite range of the values drawn when absent.
  std::optional<std::pair<double, double>> range;
  // "joint-damage": how far from the surface a crack counts (m); <= 0: the default band
  // (default_damage_band of the radii).
  double damage_band_m = 0.0;
};

// The colourings above that are keywords, not array names.
bool is_model_colouring(const std::string& by);

// Categorical colours of crack modes (1 tension, 2 shear) and smooth-joint states
// (0 open, 1 sticking, 2 sliding, 3 bonded), as drawn and shown in the legends.
Rgb crack_mode_colour(int mode);
Rgb joint_state_colour(int state);
// The contact map's colours: 1 in contact, 0 not, -1 outside the part the box halves share.
Rgb joint_contact_colour(int state);

// The disc and cylinder sizes used for "joint-state": radius kJointDiscRadius x the smaller
// particle radius, height kJointDiscThickness x that radius.
constexpr double kJointDiscRadius = 0.8;
constexpr double kJointDiscThickness = 0.4;

// One value per tuple: the array itself for one component, the Euclidean norm for more.
std::vector<double> scalar_values(const vtk::DataArray& array);

// Spheres for the points when the file has a radius_m point array, a mesh for its polygons
// and segments for its lines. Throws std::runtime_error naming the array when the colouring
// array is missing or has the wrong size, for non-positive or non-finite radii, for cell
// indices out of range, for a polygon of fewer than 3 points (naming it), and when the file
// has nothing to draw. Lines of fewer than 2 points draw nothing.
Scene state_scene(const vtk::PolyData& state, const StateColouring& colouring);

} // namespace rj::render
