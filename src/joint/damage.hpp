#pragma once
// Asperity damage of a joint surface: the cracks of the bonds near each of its triangles, the
// measure that the ParaView export, the images and the report map.
#include <cstdint>
#include <vector>

#include "contact/crack.hpp"
#include "model/model.hpp"
#include "surface/mesh.hpp"

namespace rj {

// Asperity damage: the cracks assigned to each triangle of a joint surface. A crack belongs to
// the triangle under (or over) it when it lies within band_m of the surface, measured
// vertically, or is on the joint (Crack::on_joint) at any distance; a crack beyond the
// surface's footprint goes to the triangle at the nearest point of the footprint when that
// is within band_m in plan. Other cracks count for no triangle. band_m must be > 0.
std::vector<int64_t> crack_counts(const TriangleMesh& surface, const std::vector<Crack>& cracks,
                                  double band_m);
// counts[t] / area of triangle t (m^-2); 0 for degenerate triangles.
std::vector<double> damage_per_m2(const TriangleMesh& surface, const std::vector<int64_t>& counts);
// The band used when none is given: four times the mean particle radius (two diameters either
// side of the surface); 1 mm without particles.
double default_damage_band(const std::vector<double>& radii);

// Damage on each wall's own surface. A crack belongs to the wall of its particles (side -1 the
// lower, +1 the upper; a bonded smooth joint that broke, to both), and is placed where its bond
// was when the joint was inserted: the contact point of its particles' reference positions
// (Particles::x0). That is each wall's own frame, whatever the upper block's travel since and
// wherever the broken grains went, so the cracks of the two walls are not mixed, and a
// fragment carried along still marks the asperity it came from. Cracks whose particles are
// gone count for neither wall.
struct WallCrackCounts {
  std::vector<int64_t> lower, upper; // per triangle of the model's joint surface
};
// Throws std::invalid_argument when the model has no joint or band_m is not positive.
WallCrackCounts wall_crack_counts(const Model& m, double band_m);

} // namespace rj
