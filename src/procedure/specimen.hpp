#pragma once
// Bonded-particle specimens made the PFC way: a dense random packing at the target porosity
// and a small isotropic stress (pack_box), the specimen's shape cut from its interior, where
// the packing is free of the box walls' ordering, floaters removed, parallel bonds installed
// across small gaps, and the free assembly relaxed with its locked-in stress.
#include <cstdint>
#include <string>

#include "procedure/pack.hpp"

namespace rj {

enum class SpecimenShape {
  box,      // size = edges (x, y, z)
  cylinder, // axis z; size.x() = diameter, size.z() = height
  disc,     // axis y (a Brazilian disc loaded along z); size.x() = diameter, size.y() = thickness
};

SpecimenShape parse_shape(const std::string& name);
const char* shape_name(SpecimenShape shape);

struct SpecimenSpec {
  SpecimenShape shape = SpecimenShape::cylinder;
  Vec3 size = Vec3(0.01, 0.01, 0.02); // m (see SpecimenShape)
  double rmin = 2.5e-4;               // m
  double ratio = 1.66;                // rmax / rmin
  double porosity = 0.36;             // target
  double isotropic_stress = 1e5;      // Pa, locked-in before bonding
  double bond_gap = 0.5;              // gap tolerance as a fraction of rmin
  double packing_damping = 0.4;       // local damping while packing (BoxPacking::damping)
  uint64_t seed = 1;
  int relax_steps = 2000; // most steps of the relaxation once walls are gone
};

struct SpecimenReport {
  size_t particles = 0;
  double porosity = 0.0;             // of the packing's core, 2 largest radii away from the walls
                                     // (region_porosity), before the shape is cut
  double bulk_porosity = 0.0;        // 1 - solid volume / shape volume (surface layers in)
  double coordination = 0.0;         // 2 bonds / particles
  double contact_coordination = 0.0; // touching ball-ball contacts per particle, before bonding
  size_t bonds = 0;
  size_t floaters_removed = 0;      // while packing and after cutting the shape
  double locked_in_stress_pa = 0.0; // mean contact stress inside the specimen before release
  double max_bond_gap = 0.0;        // largest surface gap of a bonded pair at bonding (m)
  double volume = 0.0;              // m3 of the shape
  int64_t steps = 0;
  double genesis_s = 0.0;
};

// Particles centred inside the shape placed with its lower corner (bounding box) at the origin.
bool inside_shape(SpecimenShape shape, const Vec3& size, const Vec3& x);
double shape_volume(SpecimenShape shape, const Vec3& size);

// Mean stress (Pa, compression positive) of the ball-ball contacts whose contact points lie
// in the axis-aligned region [lo, hi]: p = sum(Fn d) / (3 V) (Love-Weber).
double mean_contact_stress(const Model& m, const Vec3& lo, const Vec3& hi);

Model make_specimen(const Material& material, const SpecimenSpec& spec,
                    SpecimenReport* report = nullptr, const Progress& progress = {});

} // namespace rj
