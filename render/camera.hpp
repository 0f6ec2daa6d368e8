#pragma once
// Where the scene is seen from. Standard views use parallel projection so that lengths in the
// image are proportional to lengths in the model (a scale bar is then exact in the view plane).
// The shear direction is +x, the joint normal +z.
#include <array>
#include <string>

#include "render/scene.hpp"

namespace rj::render {

enum class View {
  iso,    // from (+x, -y, +z): the front, top and one end of the box
  top,    // looking down -z; x to the right, y up
  front,  // looking along +y; x to the right, z up
  section // as front, through the middle of the box (see section_plane)
};

// "iso", "top", "front" or "section"; throws std::invalid_argument listing the choices.
View parse_view(const std::string& name);
std::string to_string(View view);

struct Camera {
  Vec3 position{0, 0, 1};
  Vec3 focal_point{0, 0, 0};
  Vec3 view_up{0, 1, 0};
  bool parallel = true;
  double parallel_scale = 1.0;  // half the image height, in metres, for parallel projection
  double view_angle_deg = 30.0; // vertical, for perspective projection
};

// Frames the bounds {xmin, xmax, ymin, ymax, zmin, zmax} in an image of the given aspect
// (width / height), with margin as a fraction of the frame left free on each side, and the
// right-hand reserve_right fraction of the width kept clear (for a colour bar).
Camera camera_for(View view, const std::array<double, 6>& bounds, double aspect,
                  double margin = 0.05, double reserve_right = 0.0);

// The fraction of the width a colour bar takes (see make_colour_bar).
constexpr double kColourBarReserve = 0.16;

// The x–z plane through the centre of the bounds, normal +y (the camera looks along it).
Plane section_plane(const std::array<double, 6>& bounds);

// Image pixels per metre in the view plane of a parallel camera.
double pixels_per_metre(const Camera& camera, int image_height);

// Where a point appears in an image of the given size seen by a parallel camera: {x, y} in
// pixels from the top-left corner (pixel (i, j) covers [i, i+1) x [j, j+1)).
std::array<double, 2> project(const Camera& camera, const Vec3& point, int image_width,
                              int image_height);

} // namespace rj::render
