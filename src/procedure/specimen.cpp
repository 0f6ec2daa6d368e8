#include "procedure/specimen.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "detect/neighbor_pairs.hpp"
#include "procedure/bonding.hpp"
#include "solve/balance.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"

namespace rj {

SpecimenShape parse_shape(const std::string& name) {
  if (name == "box") return SpecimenShape::box;
  if (name == "cylinder") return SpecimenShape::cylinder;
  if (name == "disc") return SpecimenShape::disc;
  throw std::invalid_argument("unknown shape '" + name + "' (box, cylinder or disc)");
}

const char* shape_name(SpecimenShape shape) {
  switch (shape) {
  case SpecimenShape::box:
    return "box";
  case SpecimenShape::cylinder:
    return "cylinder";
  case SpecimenShape::disc:
    return "disc";
  }
  return "?";
}

bool inside_shape(SpecimenShape shape, const Vec3& size, const Vec3& x) {
  if ((x.array() < 0.0).any() || (x.array() > size.array()).any()) return false;
  const double radius = 0.5 * size.x();
  switch (shape) {
  case SpecimenShape::box:
    return true;
  case SpecimenShape::cylinder: {
    const double dx = x.x() - radius, dy = x.y() - radius;
    return dx * dx + dy * dy <= radius * radius;
  }
  case SpecimenShape::disc: {
    const double dx = x.x() - radius, dz = x.z() - radius;
    return dx * dx + dz * dz <= radius * radius;
  }
  }
  return false;
}

double shape_volume(SpecimenShape shape, const Vec3& size) {
  const double circle = 0.25 * std::numbers::pi * size.x() * size.x();
  switch (shape) {
  case SpecimenShape::box:
    return size.prod();
  case SpecimenShape::cylinder:
    return circle * size.z();
  case SpecimenShape::disc:
    return circle * size.y();
  }
  return 0.0;
}

double mean_contact_stress(const Model& m, const Vec3& lo, const Vec3& hi) {
  const Particles& p = m.particles;
  const double volume = (hi - lo).prod();
  if (!(volume > 0.0)) return 0.0;
  double sum = 0.0;
  for (const auto& [i, j] : neighbor_pairs(p.x, p.r, 0.0)) {
    const Vec3 branch = p.x[j] - p.x[i];
    const double d = branch.norm();
    const double overlap = p.r[i] + p.r[j] - d;
    if (overlap <= 0.0 || d <= 0.0) continue;
    const Vec3 point = p.x[i] + branch * ((p.r[i] - 0.5 * overlap) / d);
    if ((point.array() < lo.array()).any() || (point.array() > hi.array()).any()) continue;
    sum += m.material.contact.normal_stiffness(p.r[i], p.r[j]) * overlap * d;
  }
  return sum / (3.0 * volume);
}

namespace {

// Removes particles with fewer than min_contacts neighbours closer than gap (the ones bonding
// will join) until none is left: each removal may leave a neighbour short. Cutting the shape
// leaves surface particles that lost their outer neighbours; those held by too few bonds
// would rattle loose.
size_t remove_floaters(Model& m, int min_contacts, double gap) {
  size_t removed = 0;
  for (;;) {
    const Particles& p = m.particles;
    std::vector<int> count(p.size(), 0);
    for (const auto& [i, j] : neighbor_pairs(p.x, p.r, gap)) ++count[i], ++count[j];
    std::vector<bool> keep(p.size());
    size_t now = 0;
    for (size_t k = 0; k < p.size(); ++k) {
      keep[k] = count[k] >= min_contacts;
      now += keep[k] ? 0 : 1;
    }
    if (!now) break;
    m.particles.remove_unless(keep);
    removed += now;
  }
  if (removed) m.interactions = Interactions{};
  return removed;
}

} // namespace

Model make_specimen(const Material& material, const SpecimenSpec& spec, SpecimenReport* report,
                    const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(spec.size.minCoeff() > 0.0))
    throw std::invalid_argument("specimen: the size must be positive");
  if (!(spec.rmin > 0.0) || !(spec.ratio >= 1.0))
    throw std::invalid_argument("specimen: rmin must be positive and the radius ratio at least 1");
  if (!(spec.bond_gap > 0.0))
    throw std::invalid_argument("specimen: the bond gap must be positive");
  const double rmax = spec.rmin * spec.ratio;
  Vec3 size = spec.size;
  if (spec.shape == SpecimenShape::cylinder) size.y() = size.x();
  if (spec.shape == SpecimenShape::disc) size.z() = size.x();
  if (size.minCoeff() < 6.0 * rmax)
    throw std::invalid_argument("specimen: every dimension must be at least 6 largest radii");

  // The box walls order the first layers of particles and leave them looser: curved faces are
  // cut from a box larger by that layer. Flat faces stay those the walls made, so that platens
  // bear on all of their particles at once (a cut face is rough at the particle scale).
  const double layer = 3.0 * rmax;
  Vec3 margin = Vec3::Zero();
  if (spec.shape == SpecimenShape::cylinder) margin = Vec3(layer, layer, 0.0);
  if (spec.shape == SpecimenShape::disc) margin = Vec3(layer, 0.0, layer);
  BoxPacking pack;
  pack.size = size + 2.0 * margin;
  pack.rmin = spec.rmin;
  pack.ratio = spec.ratio;
  pack.porosity = spec.porosity;
  pack.seed = spec.seed;
  pack.isotropic_stress = spec.isotropic_stress;
  pack.damping = spec.packing_damping;
  pack.floater_gap = spec.bond_gap * spec.rmin; // rattlers held by bonds stay
  PackingReport packed;
  Model m = pack_box(material, pack, &packed, progress);
  Particles& p = m.particles;
  // The packing box spans [0, packed.box] (its geometry was scaled so that the radii are
  // the drawn ones): the flat faces are its walls.
  Vec3 shift = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (margin[a] == 0.0)
      size[a] = packed.box[a];
    else
      shift[a] = 0.5 * (packed.box[a] - size[a]); // the curved faces cut from the middle
  }
  for (Vec3& x : p.x) x -= shift;
  p.x0 = p.x;
  p.x_ref = p.x;

  // Locked-in stress of the packing, measured where the specimen's core will be.
  Vec3 core_lo = Vec3::Constant(2.0 * rmax), core_hi = size - Vec3::Constant(2.0 * rmax);
  if (spec.shape != SpecimenShape::box) {
    // The largest box inside the cylinder or disc, away from its faces.
    const double half = 0.5 * size.x() / std::sqrt(2.0) - 2.0 * rmax;
    const Vec3 c = 0.5 * size;
    for (int a : {0, spec.shape == SpecimenShape::cylinder ? 1 : 2})
      core_lo[a] = c[a] - half, core_hi[a] = c[a] + half;
  }
  const double locked_in = mean_contact_stress(m, core_lo, core_hi);

  std::vector<bool> keep(p.size());
  for (size_t k = 0; k < p.size(); ++k) keep[k] = inside_shape(spec.shape, size, p.x[k]);
  p.remove_unless(keep);
  m.walls.clear();
  m.interactions = Interactions{};
  const double gap = spec.bond_gap * spec.rmin;
  const size_t floaters = remove_floaters(m, pack.min_contacts, gap);

  double contacts = 0.0;
  for (const auto& pair : neighbor_pairs(p.x, p.r, 0.0)) contacts += 2.0, (void)pair;
  const double contact_coordination = p.size() ? contacts / static_cast<double>(p.size()) : 0.0;

  const size_t bonds = install_bonds(m, gap);
  double max_gap = 0.0;
  for (const ParallelBond& b : m.bonds)
    max_gap = std::max(max_gap, (p.x[b.j] - p.x[b.i]).norm() - p.r[b.i] - p.r[b.j]);
  if (progress) {
    std::ostringstream msg;
    msg << "cut a " << shape_name(spec.shape) << " of " << p.size() << " particles, " << bonds
        << " bonds; locked-in stress " << locked_in << " Pa";
    progress(msg.str());
  }

  // Released from the walls, the bonded assembly relaxes the part of its locked-in stress the
  // bonds do not hold.
  rebuild_neighbors(m, true);
  int64_t relaxed = 0;
  for (; relaxed < spec.relax_steps; relaxed += 100) {
    cycle(m, 100);
    if (unbalanced_force_ratio(m) < 1e-3) break;
  }
  for (size_t k = 0; k < p.size(); ++k) p.v[k].setZero(), p.w[k].setZero();
  p.x0 = p.x;
  m.time = 0.0;
  m.step = 0;
  m.cracks.clear();
  rebuild_neighbors(m, true);
  m.last_build_step = 0;

  if (report) {
    report->particles = p.size();
    report->volume = shape_volume(spec.shape, size);
    report->porosity = packed.porosity;
    report->bulk_porosity = 1.0 - solid_volume(p) / report->volume;
    report->bonds = bonds;
    report->coordination = bond_coordination(m);
    report->contact_coordination = contact_coordination;
    report->floaters_removed = packed.floaters_removed + floaters;
    report->locked_in_stress_pa = locked_in;
    report->max_bond_gap = max_gap;
    report->steps = packed.steps + relaxed;
    report->genesis_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return m;
}

} // namespace rj
