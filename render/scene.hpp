#pragma once
// What to draw, independent of any file format: particles, crack discs, surfaces, segments and
// the annotations around them. Coordinates are in metres. Colour vectors hold either one colour
// per item or a single colour for all.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/image.hpp"

namespace rj::render {

using Vec3 = std::array<double, 3>;

// Drawn as sphere impostors (one point each, shaded per pixel), not as triangle meshes, so
// that 10^5 particles stay interactive.
struct Spheres {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<Rgb> colours;
  // Unlit spheres show a flat colour: used for the cut faces of a section.
  bool lit = true;
};

// Flat circular discs with a normal, e.g. cracks between bonded particles.
struct Discs {
  std::vector<Vec3> centres;
  std::vector<Vec3> normals; // need not be unit length; zero length is an error
  std::vector<double> radii;
  std::vector<Rgb> colours;
  int segments = 24; // polygon edges per disc
  // > 0: each disc is a short cylinder of height thickness x its radius, centred on the disc,
  // so that it stays visible edge-on (smooth-joint contacts in a section).
  double thickness = 0.0;
  // > 0: in a section, a disc whose centre lies within section_slab x its radius of the plane
  // is kept whole (not clipped) even where it does not reach the plane, so that a section
  // shows the contacts or cracks of the slab of particles it cuts.
  double section_slab = 0.0;
};

// Polygons (triangles or more vertices, convex) with one colour per polygon: the joint surface
// coloured by damage, walls.
struct Mesh {
  std::vector<Vec3> points;
  std::vector<int64_t> connectivity; // point indices of every polygon, concatenated
  std::vector<int64_t> offsets;      // end of each polygon in connectivity (VTK convention)
  std::vector<Rgb> colours;          // per polygon
  bool lit = true;
  double opacity = 1.0;

  void add_polygon(std::initializer_list<int64_t> ids);
  size_t polygon_count() const { return offsets.size(); }
};

// Straight segments: bonds, contacts, force chains.
struct Lines {
  std::vector<Vec3> points;
  std::vector<std::array<int64_t, 2>> segments;
  std::vector<Rgb> colours; // per segment
  double width_px = 1.0;
};

struct ColourBar {
  std::string title;
  Colormap map = Colormap::sequential();
  double min = 0.0, max = 1.0;
};

// A key for categorical colours (joint side, crack mode, contact state).
struct LegendEntry {
  std::string label;
  Rgb colour;
};

struct Plane {
  Vec3 origin{0, 0, 0};
  Vec3 normal{0, 1, 0};
};

struct Scene {
  Rgb background{0, 0, 0};
  std::vector<Spheres> spheres;
  std::vector<Discs> discs;
  std::vector<Mesh> meshes;
  std::vector<Lines> lines;
  std::optional<ColourBar> colour_bar;
  // Drawn in the right-hand strip like the colour bar (below it when both are present).
  std::vector<LegendEntry> legend;
  // A bar of round length in the lower left corner; only meaningful for parallel projection.
  bool scale_bar = false;
  // Meshes and lines keep only the half space the plane's normal points into.
  std::optional<Plane> clip;
  // Bounds {xmin, xmax, ymin, ymax, zmin, zmax} that bounds() includes besides the geometry:
  // the specimen's box when its particles are not drawn (cracks, joint states), so that the
  // camera frames the whole specimen. A scene with frame bounds may have no geometry at all.
  std::optional<std::array<double, 6>> frame;

  // Whether there is anything to draw (frame aside).
  bool has_geometry() const;
  // Appends other's spheres, discs, meshes and lines (not its annotations or settings).
  void add_geometry(const Scene& other);

  // Axis-aligned bounds {xmin, xmax, ymin, ymax, zmin, zmax} of everything, radii included,
  // and of frame. Throws std::runtime_error if the scene is empty and has no frame.
  std::array<double, 6> bounds() const;

  // Throws std::invalid_argument naming the item when sizes disagree, indices are out of range,
  // radii are negative or not finite, or a disc normal is zero.
  void validate() const;
};

// The scene as cut by plane, seen from the side the normal points away from: each sphere that
// the plane crosses becomes a flat disc of the cut's radius lying in the plane, spheres the
// plane misses are dropped, discs are kept where they cross the plane, meshes and lines are
// clipped to the far half.
Scene section(const Scene& scene, const Plane& plane);

} // namespace rj::render
