#pragma once
// PFC-style genesis of a dense random packing in a box of fixed rigid walls: particles placed
// at random (without overlap) at a fraction of their size, radii grown by a uniform factor
// with frictionless contacts until the packing jams, then scaled slightly (a uniform
// multiplier, iterated with secant updates between equilibria) until the mean contact stress
// inside equals the requested isotropic stress, floaters removed. The walls never move: the
// whole geometry is finally scaled back so that the radii are the drawn ones (linear
// contacts make the stress invariant under that scaling); PackingReport::box has the box's
// final edges. The packing is made under a lighter local damping than the material's
// (BoxPacking::damping; the material's is restored at the end): the heavier it is, the less
// the particles rearrange as they grow and the looser the jammed packing, the more so the
// larger the packing (docs/specimen.md).
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "model/model.hpp"
#include "model/porosity.hpp"

namespace rj {

struct BoxPacking {
  Vec3 size = Vec3::Constant(0.01); // box edges (m) for the radii drawn; the box spans [0, size]
  double rmin = 2.5e-4;             // m
  double ratio = 1.66;              // rmax / rmin
  double porosity = 0.36;           // box porosity the number of particles is drawn for
  uint64_t seed = 1;
  double initial_scale = 0.75;    // radii at placement, as a fraction of the drawn ones
  int expansion_stages = 40;      // radius growth: stages of steps_per_stage steps each up to
  int steps_per_stage = 25;       // the drawn radii (the growth stops earlier once jammed)
  double overcompression = 0.02;  // the growth ends at this much below the box porosity
  double damping = 0.4;           // local damping while packing (< 0: the material's)
  double isotropic_stress = 1e6;  // Pa: mean contact stress inside after settling (locked-in)
  double stress_tolerance = 0.05; // relative
  int max_settle_steps = 6000;    // budget of the radius scaling to the isotropic stress
  int steps_per_round = 500;      // most steps between two radius scalings
  double jammed_contacts = 6.0;   // the growth stops at this many contacts per particle
  int min_contacts = 3;           // particles with fewer neighbours are floaters, removed
  double floater_gap = 0.0;       // m: neighbours closer than this count (0: touching)
};

struct PackingReport {
  size_t particles = 0;
  size_t floaters_removed = 0;
  double porosity = 0.0;             // inside the core (2 largest radii from the walls)
  double box_porosity = 0.0;         // 1 - solid volume / box volume (walls' loose layers in)
  double isotropic_stress = 0.0;     // mean contact stress in the core at the end (Pa)
  double wall_stress = 0.0;          // mean wall stress at the end (Pa)
  double contact_coordination = 0.0; // mean touching contacts per particle
  int64_t steps = 0;
  int scaling_rounds = 0; // radius scalings to reach the isotropic stress
  double unbalanced_ratio = 0.0;
  Vec3 box = Vec3::Zero(); // the box's edges at the end
};

using Progress = std::function<void(const std::string&)>;

// The box with its six walls (named x-, x+, y-, y+, z-, z+) and the packed particles.
Model pack_box(const Material& material, const BoxPacking& spec, PackingReport* report = nullptr,
               const Progress& progress = {});

// Mean normal stress on the walls (Pa, compression positive).
double mean_wall_stress(const Model& m);

// Mean volume of a sphere whose radius is uniform in [rmin, rmax].
double mean_sphere_volume(double rmin, double rmax);

// Porosity of the axis-aligned region [lo, hi]: 1 - (volume of the spheres inside it) /
// its volume, each sphere cut by the region's faces (exact for a sphere crossing one face;
// the product of the per-axis slab fractions where it crosses an edge or a corner).
double region_porosity(const Particles& p, const Vec3& lo, const Vec3& hi);

// Mean stress (Pa, compression positive) of the touching ball-ball pairs of the neighbour
// lists whose contact points lie in [lo, hi]: p = sum(Fn d) / (3 V) (Love-Weber).
double region_contact_stress(const Model& m, const Vec3& lo, const Vec3& hi);

} // namespace rj
