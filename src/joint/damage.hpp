#pragma once
// Asperity damage of a joint surface: the cracks of the bonds near each of its triangles, the
// measure that the ParaView export, the images and the report map.
#include <cstdint>
#include <vector>

#include "contact/crack.hpp"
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

} // namespace rj
