#pragma once
// PFC-style genesis of a dense random packing in a box of rigid walls: particles placed at
// random at a fraction of their size, radii expanded in stages to the target porosity with
// frictionless contacts, then the walls servo-controlled until they feel the requested
// isotropic stress (the box grows; PackingReport::box has its final edges), floaters removed.
#include <cstdint>
#include <functional>
#include <string>

#include "model/model.hpp"

namespace rj {

struct BoxPacking {
  Vec3 size = Vec3::Constant(0.01); // box edges (m); the box spans [0, size]
  double rmin = 2.5e-4;             // m
  double ratio = 1.66;              // rmax / rmin
  double porosity = 0.36;           // porosity the radius expansion reaches in the box, before
                                    // the walls back off to the isotropic stress
  uint64_t seed = 1;
  double initial_scale = 0.5; // radii at placement, as a fraction of the final ones
  int expansion_stages = 20;
  int steps_per_stage = 150;
  double isotropic_stress = 1e6;   // Pa: the walls' mean stress after settling (locked-in)
  double stress_tolerance = 0.1;   // relative
  double equilibrium_ratio = 1e-2; // mean unbalanced force / mean contact force to stop
  int max_settle_steps = 20000;
  int min_contacts = 3; // particles with fewer are floaters and removed
};

struct PackingReport {
  size_t particles = 0;
  size_t floaters_removed = 0;
  double porosity = 0.0;
  double isotropic_stress = 0.0;     // mean wall stress at the end (Pa)
  double contact_coordination = 0.0; // mean touching contacts per particle
  int64_t steps = 0;
  double unbalanced_ratio = 0.0;
  Vec3 box = Vec3::Zero(); // the box's edges at the end (the walls moved to the stress)
};

using Progress = std::function<void(const std::string&)>;

// The box with its six walls (named x-, x+, y-, y+, z-, z+) and the packed particles.
Model pack_box(const Material& material, const BoxPacking& spec, PackingReport* report = nullptr,
               const Progress& progress = {});

// Mean normal stress on the walls (Pa, compression positive).
double mean_wall_stress(const Model& m);

// Mean volume of a sphere whose radius is uniform in [rmin, rmax].
double mean_sphere_volume(double rmin, double rmax);

} // namespace rj
