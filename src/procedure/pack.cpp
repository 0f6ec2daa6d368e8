#include "procedure/pack.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "model/random.hpp"
#include "solve/balance.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"

namespace rj {

double mean_wall_stress(const Model& m) {
  if (m.walls.empty()) return 0.0;
  double sum = 0.0;
  for (const Wall& w : m.walls) sum += w.normal_stress();
  return sum / static_cast<double>(m.walls.size());
}

double mean_sphere_volume(double rmin, double rmax) {
  // E[r^3] for r uniform on [rmin, rmax].
  const double er3 = rmax > rmin ? (std::pow(rmax, 4) - std::pow(rmin, 4)) / (4.0 * (rmax - rmin))
                                 : rmin * rmin * rmin;
  return 4.0 / 3.0 * std::numbers::pi * er3;
}

namespace {

// Fraction of a sphere's volume whose coordinate along an axis lies in [lo, hi] (c the
// centre's coordinate, r the radius).
double slab_fraction(double c, double r, double lo, double hi) {
  auto below = [r](double t) {
    const double u = std::clamp(t / r, -1.0, 1.0);
    return 0.25 * (2.0 + 3.0 * u - u * u * u);
  };
  return below(hi - c) - below(lo - c);
}

} // namespace

double region_porosity(const Particles& p, const Vec3& lo, const Vec3& hi) {
  const double volume = (hi - lo).prod();
  if (!(volume > 0.0)) return 0.0;
  double solid = 0.0;
  for (size_t k = 0; k < p.size(); ++k) {
    double f = 1.0;
    for (int a = 0; a < 3 && f > 0.0; ++a) f *= slab_fraction(p.x[k][a], p.r[k], lo[a], hi[a]);
    if (f > 0.0) solid += f * 4.0 / 3.0 * std::numbers::pi * p.r[k] * p.r[k] * p.r[k];
  }
  return 1.0 - solid / volume;
}

double region_contact_stress(const Model& m, const Vec3& lo, const Vec3& hi) {
  const Particles& p = m.particles;
  const double volume = (hi - lo).prod();
  if (!(volume > 0.0)) return 0.0;
  double sum = 0.0;
  for (const Pair& pr : m.interactions.pairs) {
    const Vec3 branch = p.x[pr.j] - p.x[pr.i];
    const double d = branch.norm();
    const double overlap = p.r[pr.i] + p.r[pr.j] - d;
    if (overlap <= 0.0 || d <= 0.0) continue;
    const Vec3 point = p.x[pr.i] + branch * ((p.r[pr.i] - 0.5 * overlap) / d);
    if ((point.array() < lo.array()).any() || (point.array() > hi.array()).any()) continue;
    sum += m.material.contact.normal_stiffness(p.r[pr.i], p.r[pr.j]) * overlap * d;
  }
  return sum / (3.0 * volume);
}

namespace {

// Random positions without overlap at the placement radii (random sequential addition on a
// grid of cells); a particle that finds no free place in its tries goes where it overlaps
// least.
void place_particles(Model& m, const std::vector<double>& radius, double scale, const Vec3& L,
                     Random& rnd) {
  const double rmax = *std::max_element(radius.begin(), radius.end()) * scale;
  const double cell = 2.0 * rmax;
  const std::array<int, 3> dims{std::max(1, static_cast<int>(L.x() / cell)),
                                std::max(1, static_cast<int>(L.y() / cell)),
                                std::max(1, static_cast<int>(L.z() / cell))};
  std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  auto coord = [&](double v, int a) {
    return std::clamp(static_cast<int>(v / L[a] * dims[a]), 0, dims[a] - 1);
  };
  std::vector<Vec3> xs;
  std::vector<double> rs;
  xs.reserve(radius.size());
  rs.reserve(radius.size());
  for (double r0 : radius) {
    const double r = scale * r0;
    Vec3 best = Vec3::Zero();
    double best_overlap = 1e300;
    for (int attempt = 0; attempt < 60 && best_overlap > 0.0; ++attempt) {
      const Vec3 x(rnd.uniform(r, L.x() - r), rnd.uniform(r, L.y() - r), rnd.uniform(r, L.z() - r));
      double worst = 0.0;
      const int cx = coord(x.x(), 0), cy = coord(x.y(), 1), cz = coord(x.z(), 2);
      for (int iz = std::max(0, cz - 1); iz <= std::min(dims[2] - 1, cz + 1); ++iz)
        for (int iy = std::max(0, cy - 1); iy <= std::min(dims[1] - 1, cy + 1); ++iy)
          for (int ix = std::max(0, cx - 1); ix <= std::min(dims[0] - 1, cx + 1); ++ix)
            for (uint32_t q : cells[(static_cast<size_t>(iz) * dims[1] + iy) * dims[0] + ix])
              worst = std::max(worst, r + rs[q] - (xs[q] - x).norm());
      if (worst < best_overlap) best_overlap = worst, best = x;
    }
    cells[(static_cast<size_t>(coord(best.z(), 2)) * dims[1] + coord(best.y(), 1)) * dims[0] +
          coord(best.x(), 0)]
        .push_back(static_cast<uint32_t>(xs.size()));
    xs.push_back(best);
    rs.push_back(r);
  }
  for (size_t k = 0; k < xs.size(); ++k) m.particles.add(xs[k], rs[k], m.material.density);
}

// Touching ball-ball contacts per particle (each contact counts at both ends).
double touching_per_particle(const Model& m) {
  const Particles& p = m.particles;
  size_t n = 0;
  for (const Pair& pr : m.interactions.pairs) {
    const double reach = p.r[pr.i] + p.r[pr.j];
    n += (p.x[pr.j] - p.x[pr.i]).squaredNorm() < reach * reach ? 1 : 0;
  }
  return p.size() ? 2.0 * static_cast<double>(n) / static_cast<double>(p.size()) : 0.0;
}

// The areas over which the six walls of a box [0, L] measure their stresses.
void set_box_wall_areas(Model& m, const Vec3& L) {
  m.walls[0].area = m.walls[1].area = L.y() * L.z();
  m.walls[2].area = m.walls[3].area = L.x() * L.z();
  m.walls[4].area = m.walls[5].area = L.x() * L.y();
}

// --- the phases of pack_box --------------------------------------------------------------

void check_spec(const BoxPacking& spec) {
  if (!(spec.rmin > 0.0) || !(spec.ratio >= 1.0))
    throw std::invalid_argument("packing: rmin must be positive and the radius ratio at least 1");
  if (!porosity_in_bounds(spec.porosity))
    throw std::invalid_argument(porosity_bounds_message("packing: porosity", spec.porosity));
  if (!(spec.initial_scale > 0.0 && spec.initial_scale <= 1.0))
    throw std::invalid_argument("packing: the initial radius scale must lie in (0, 1]");
  if (spec.size.minCoeff() < 4.0 * spec.rmin * spec.ratio)
    throw std::invalid_argument("packing: the box must be at least 4 largest radii across");
}

// Six fixed walls around the box [0, L], with a model frictionless while it packs, as in PFC
// genesis.
Model walled_box(const Material& material, const BoxPacking& spec) {
  Model m;
  m.material = material;
  m.material.contact.friction = 0.0;
  // A lighter local damping while packing lets the growing particles rearrange into a denser
  // jammed packing; under the usual 0.7 the jamming porosity rises with the packing's size.
  if (spec.damping >= 0.0) m.material.damping = spec.damping;
  m.seed = spec.seed;
  m.skin = 0.2 * spec.rmin;
  const Vec3 L = spec.size;
  m.walls.push_back(Wall::plane("x-", Vec3(0, 0, 0), Vec3::UnitX()));
  m.walls.push_back(Wall::plane("x+", Vec3(L.x(), 0, 0), -Vec3::UnitX()));
  m.walls.push_back(Wall::plane("y-", Vec3(0, 0, 0), Vec3::UnitY()));
  m.walls.push_back(Wall::plane("y+", Vec3(0, L.y(), 0), -Vec3::UnitY()));
  m.walls.push_back(Wall::plane("z-", Vec3(0, 0, 0), Vec3::UnitZ()));
  m.walls.push_back(Wall::plane("z+", Vec3(0, 0, L.z()), -Vec3::UnitZ()));
  set_box_wall_areas(m, L);
  return m;
}

// Final radii, uniform on [rmin, rmax], drawn until their volume fills the solid fraction of
// the box.
std::vector<double> draw_radii(const BoxPacking& spec, Random& rnd) {
  const double solid_target = (1.0 - spec.porosity) * spec.size.prod();
  std::vector<double> radius;
  double solid = 0.0;
  while (solid < solid_target) {
    const double r = rnd.uniform(spec.rmin, spec.rmin * spec.ratio);
    radius.push_back(r);
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return radius;
}

// A packing while it settles: every radius is the same multiple (scale) of its drawn one.
struct GrowingPacking {
  Model m;
  std::vector<double> radius; // drawn, by particle id
  double density;
  double rmax;
  // The core, where the walls' ordered layers do not reach: stress and porosity are measured
  // there.
  Vec3 core_lo, core_hi;
  double scale;          // radii = scale x drawn radii
  double scale_at_build; // at the last neighbour-list build
  int64_t build_seen;
  int64_t steps = 0;
  int64_t settle_start = 0; // steps when the radius scaling began

  void set_scale(double s) {
    Particles& p = m.particles;
    for (size_t k = 0; k < p.size(); ++k) {
      // Radii are drawn in id order; particles are reordered at neighbour builds.
      p.r[k] = s * radius[p.id[k]];
      p.set_density(k, density);
    }
    scale = s;
    // The lists hold pairs closer than the skin at the last build; grown radii use up part
    // of it, so rebuild before growth plus motion could reach an unlisted pair.
    double moved = 0.0;
    for (size_t k = 0; k < p.size(); ++k) moved = std::max(moved, (p.x[k] - p.x_ref[k]).norm());
    if (2.0 * moved + 2.0 * std::max(0.0, scale - scale_at_build) * rmax > 0.6 * m.skin)
      invalidate_neighbors(m);
  }
  void run(int64_t n) {
    cycle(m, n);
    steps += n;
    if (m.last_build_step != build_seen) build_seen = m.last_build_step, scale_at_build = scale;
  }
  double core_stress() const { return region_contact_stress(m, core_lo, core_hi); }
  // The derivative of the mean core stress with respect to ln(scale) if the packing deformed
  // affinely: an upper bound of the packing's, which rearranges.
  double affine_stiffness() const {
    const Particles& p = m.particles;
    double sum = 0.0;
    for (const Pair& pr : m.interactions.pairs) {
      const Vec3 branch = p.x[pr.j] - p.x[pr.i];
      const double d = branch.norm();
      const double overlap = p.r[pr.i] + p.r[pr.j] - d;
      if (overlap <= 0.0) continue;
      const Vec3 point = p.x[pr.i] + branch * ((p.r[pr.i] - 0.5 * overlap) / d);
      if ((point.array() < core_lo.array()).any() || (point.array() > core_hi.array()).any())
        continue;
      sum += m.material.contact.normal_stiffness(p.r[pr.i], p.r[pr.j]) * d * d;
    }
    return sum / (3.0 * (core_hi - core_lo).prod());
  }
};

// Radius growth with fixed walls, in stages of equal porosity decrements (each stage's
// uniform multiplier from the current and the stage's box porosity), to a box porosity
// below the jamming one: the packing ends overcompressed and the scaling below relaxes it.
// Returns the core stress.
double grow_past_jamming(GrowingPacking& g, const BoxPacking& spec) {
  const double n_start = 1.0 - (1.0 - spec.porosity) * std::pow(spec.initial_scale, 3);
  const double n_end = spec.porosity - spec.overcompression;
  for (int stage = 1; stage <= spec.expansion_stages; ++stage) {
    const double n_stage = n_start + (n_end - n_start) * stage / spec.expansion_stages;
    const double n_now = 1.0 - (1.0 - spec.porosity) * std::pow(g.scale, 3);
    g.set_scale(g.scale * std::cbrt((1.0 - n_stage) / (1.0 - n_now)));
    g.run(spec.steps_per_stage);
    // Past jamming: a frictionless packing is isostatic at 6 contacts per particle.
    if (touching_per_particle(g.m) > spec.jammed_contacts) break;
  }
  return g.core_stress();
}

// Radius scaling to the isotropic stress, first part: from the overcompressed packing, rounds
// of a few hundred steps, each ended by a uniform radius multiplier from a secant on the last
// two rounds' core stresses (about linear in the scale), until the stress is within a decade
// of the target. Returns the core stress; counts the rounds.
double scale_down_to_target(GrowingPacking& g, const BoxPacking& spec, double stress, int& rounds,
                            const Progress& progress) {
  const double target = spec.isotropic_stress;
  double prev_s = 0.0, prev_p = -1.0;
  while (g.steps - g.settle_start < spec.max_settle_steps / 2) {
    double last = -1.0;
    for (int64_t k = 0; k < spec.steps_per_round; k += 100) {
      g.run(100);
      stress = g.core_stress();
      if (k >= 100 && std::abs(stress - last) < 0.02 * stress) break;
      last = stress;
    }
    ++rounds;
    if (progress) {
      std::ostringstream msg;
      msg << "radius scale " << g.scale << ": core stress " << stress << " Pa";
      progress(msg.str());
    }
    if (stress < 10.0 * target) break;
    const double stiff = g.affine_stiffness() + stress;
    double next = g.scale * (1.0 + (target - stress) / stiff); // affine: too small a step
    if (prev_p > stress && g.scale < prev_s)
      next = g.scale + (target - stress) * (g.scale - prev_s) / (stress - prev_p);
    next = std::clamp(next, 0.97 * g.scale, g.scale);
    prev_s = g.scale, prev_p = stress;
    g.set_scale(next);
  }
  return stress;
}

// Second part: within a decade of the requested stress, where a frictionless packing creeps
// (its stress relaxes at a fixed scale as it rearranges), a small correction every 50 steps
// with the gain of the affine stiffness (which cannot overshoot), until the stress has stayed
// within the tolerance for 300 steps. Returns the core stress.
double hold_at_target(GrowingPacking& g, const BoxPacking& spec, double stress) {
  const double target = spec.isotropic_stress;
  std::array<double, 6> window{}; // the core stress every 50 steps, the last 300 steps'
  size_t samples = 0;
  double integral = 0.0;
  while (g.steps - g.settle_start < spec.max_settle_steps) {
    g.run(50);
    stress = g.core_stress();
    // A packing this close to unjamming breathes: its stress swings by a few per cent over a
    // few hundred steps. Done when the mean of the last 300 steps' samples is within the
    // tolerance and none of them is off by more than twice it.
    window[samples++ % window.size()] = stress;
    if (samples >= window.size()) {
      double mean = 0.0, worst = 0.0;
      for (double v : window) mean += v / static_cast<double>(window.size());
      for (double v : window) worst = std::max(worst, std::abs(v - target));
      if (std::abs(mean - target) <= spec.stress_tolerance * target &&
          worst <= 2.0 * spec.stress_tolerance * target)
        break;
    }
    // Proportional-integral: the integral term keeps pace with the creep. It restarts when
    // the error changes sign, so that what it gathered while the packing crept down from
    // above does not carry the radii past the target (the packing would unjam).
    if ((target - stress) * integral < 0.0) integral = 0.0;
    integral = std::clamp(integral + 0.25 * (target - stress), -10.0 * target, 10.0 * target);
    const double stiff = g.affine_stiffness() + stress;
    const double factor = stiff > 0.0 ? (0.5 * (target - stress) + integral) / stiff : 1e-4;
    g.set_scale(g.scale * (1.0 + std::clamp(factor, -2e-3, 2e-3)));
  }
  return stress;
}

// Scales the whole geometry back so the radii are the drawn ones: overlaps and stiffnesses
// scale with the lengths, so forces go with the square of the lengths and the stresses stay.
// Returns the factor.
double back_to_drawn_radii(GrowingPacking& g) {
  Particles& p = g.m.particles;
  const double back = 1.0 / g.scale;
  for (size_t k = 0; k < p.size(); ++k) {
    p.x[k] *= back;
    p.r[k] = g.radius[p.id[k]];
    p.set_density(k, g.density);
  }
  for (Wall& w : g.m.walls) w.point *= back;
  return back;
}

// Floaters carry no load: removes them (those with fewer than min_contacts neighbours closer
// than floater_gap, walls included) and returns how many there were.
size_t remove_floaters(Model& m, const BoxPacking& spec) {
  Particles& p = m.particles;
  rebuild_neighbors(m, true);
  std::vector<int> counts(p.size(), 0);
  for (const Pair& pr : m.interactions.pairs)
    if ((p.x[pr.j] - p.x[pr.i]).norm() < p.r[pr.i] + p.r[pr.j] + spec.floater_gap)
      ++counts[pr.i], ++counts[pr.j];
  for (const Wall& w : m.walls)
    for (size_t k = 0; k < p.size(); ++k)
      if (w.distance(p.x[k]) < p.r[k] + spec.floater_gap) ++counts[k];
  std::vector<bool> keep(p.size());
  size_t removed = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    keep[k] = counts[k] >= spec.min_contacts;
    removed += keep[k] ? 0 : 1;
  }
  if (removed) {
    p.remove_unless(keep);
    m.interactions = Interactions{};
  }
  return removed;
}

// The packing at rest with the material's own friction and damping, its clock at zero.
void ready_for_use(Model& m, const Material& material) {
  Particles& p = m.particles;
  for (size_t k = 0; k < p.size(); ++k) p.v[k].setZero(), p.w[k].setZero();
  p.x0 = p.x;
  m.material.contact.friction = material.contact.friction;
  m.material.damping = material.damping;
  rebuild_neighbors(m, true);
  m.time = 0.0;
  m.step = 0;
  m.last_build_step = 0;
}

} // namespace

Model pack_box(const Material& material, const BoxPacking& spec, PackingReport* report,
               const Progress& progress) {
  check_spec(spec);
  const Vec3 L = spec.size;
  GrowingPacking g{walled_box(material, spec),
                   {},
                   material.density,
                   spec.rmin * spec.ratio,
                   Vec3::Zero(),
                   Vec3::Zero(),
                   spec.initial_scale,
                   spec.initial_scale,
                   0};
  Random rnd(mix64(spec.seed));
  g.radius = draw_radii(spec, rnd);
  place_particles(g.m, g.radius, spec.initial_scale, L, rnd);
  g.build_seen = g.m.last_build_step;
  g.core_lo = Vec3::Constant(2.0 * g.rmax), g.core_hi = L - Vec3::Constant(2.0 * g.rmax);
  if (progress) {
    std::ostringstream msg;
    msg << "packing " << g.radius.size() << " particles in a " << L.x() << " x " << L.y() << " x "
        << L.z() << " m box";
    progress(msg.str());
  }

  double stress = grow_past_jamming(g, spec);
  if (progress) {
    std::ostringstream msg;
    msg << "radii grown to " << g.scale << " of the drawn ones in " << g.steps
        << " steps; core stress " << stress << " Pa";
    progress(msg.str());
  }
  int rounds = 0;
  g.settle_start = g.steps;
  stress = scale_down_to_target(g, spec, stress, rounds, progress);
  stress = hold_at_target(g, spec, stress);
  const double ratio = unbalanced_force_ratio(g.m);
  if (progress) {
    std::ostringstream msg;
    msg << "radius scale " << g.scale << ": core stress " << stress << " Pa, unbalanced ratio "
        << ratio;
    progress(msg.str());
  }

  const double wall_stress = mean_wall_stress(g.m);
  const double back = back_to_drawn_radii(g);
  Model& m = g.m;
  const Vec3 box = L * back;
  set_box_wall_areas(m, box);
  if (report) report->box = box;
  const Vec3 core_lo = g.core_lo * back, core_hi = g.core_hi * back;
  const double porosity_before = region_porosity(m.particles, core_lo, core_hi);
  const size_t removed = remove_floaters(m, spec);
  ready_for_use(m, material);
  if (progress) {
    std::ostringstream msg;
    msg << "settled in " << rounds << " radius scalings, " << g.steps << " steps: core stress "
        << stress << " Pa (target " << spec.isotropic_stress << "), core porosity "
        << porosity_before << " (" << region_porosity(m.particles, core_lo, core_hi)
        << " after removing floaters), " << removed << " floaters removed";
    progress(msg.str());
  }

  if (report) {
    const Particles& p = m.particles;
    report->particles = p.size();
    report->floaters_removed = removed;
    report->porosity = region_porosity(p, core_lo, core_hi);
    report->box_porosity = 1.0 - solid_volume(p) / box.prod();
    const std::vector<int> c = contact_counts(m, false);
    double sum = 0;
    for (int v : c) sum += v;
    report->contact_coordination = p.size() ? sum / static_cast<double>(p.size()) : 0.0;
    report->steps = g.steps;
    report->scaling_rounds = rounds;
    report->unbalanced_ratio = ratio;
    report->isotropic_stress = region_contact_stress(m, core_lo, core_hi);
    report->wall_stress = wall_stress;
  }
  return std::move(g.m);
}

} // namespace rj
