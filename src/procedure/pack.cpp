#include "procedure/pack.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "detect/neighbor_pairs.hpp"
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

Model pack_box(const Material& material, const BoxPacking& spec, PackingReport* report,
               const Progress& progress) {
  if (!(spec.rmin > 0.0) || !(spec.ratio >= 1.0))
    throw std::invalid_argument("packing: rmin must be positive and the radius ratio at least 1");
  if (!(spec.porosity > 0.2 && spec.porosity < 0.9))
    throw std::invalid_argument("packing: porosity must lie between 0.2 and 0.9");
  const double rmax = spec.rmin * spec.ratio;
  if (spec.size.minCoeff() < 4.0 * rmax)
    throw std::invalid_argument("packing: the box must be at least 4 largest radii across");

  Model m;
  m.material = material;
  m.material.contact.friction = 0.0; // frictionless while packing, as in PFC genesis
  m.seed = spec.seed;
  m.skin = 0.2 * spec.rmin;
  Vec3 L = spec.size;
  m.walls.push_back(Wall::plane("x-", Vec3(0, 0, 0), Vec3::UnitX()));
  m.walls.push_back(Wall::plane("x+", Vec3(L.x(), 0, 0), -Vec3::UnitX()));
  m.walls.push_back(Wall::plane("y-", Vec3(0, 0, 0), Vec3::UnitY()));
  m.walls.push_back(Wall::plane("y+", Vec3(0, L.y(), 0), -Vec3::UnitY()));
  m.walls.push_back(Wall::plane("z-", Vec3(0, 0, 0), Vec3::UnitZ()));
  m.walls.push_back(Wall::plane("z+", Vec3(0, 0, L.z()), -Vec3::UnitZ()));
  m.walls[0].area = m.walls[1].area = L.y() * L.z();
  m.walls[2].area = m.walls[3].area = L.x() * L.z();
  m.walls[4].area = m.walls[5].area = L.x() * L.y();

  // Draw final radii until their volume fills the solid fraction of the box.
  Random rnd(mix64(spec.seed));
  const double box_volume = L.x() * L.y() * L.z();
  const double solid_target = (1.0 - spec.porosity) * box_volume;
  std::vector<double> radius;
  double solid = 0.0;
  while (solid < solid_target) {
    const double r = rnd.uniform(spec.rmin, rmax);
    radius.push_back(r);
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  for (double r : radius) {
    const double s = spec.initial_scale * r;
    const Vec3 x(rnd.uniform(s, L.x() - s), rnd.uniform(s, L.y() - s), rnd.uniform(s, L.z() - s));
    m.particles.add(x, s, material.density);
  }
  if (progress) {
    std::ostringstream msg;
    msg << "packing " << radius.size() << " particles in a " << L.x() << " x " << L.y() << " x "
        << L.z() << " m box to porosity " << spec.porosity;
    progress(msg.str());
  }

  // Radius expansion in stages; masses follow the radii.
  Particles& p = m.particles;
  for (int stage = 1; stage <= spec.expansion_stages; ++stage) {
    const double scale =
        spec.initial_scale + (1.0 - spec.initial_scale) * stage / spec.expansion_stages;
    for (size_t k = 0; k < p.size(); ++k) {
      // Radii are drawn in id order; particles may have been reordered since.
      p.r[k] = scale * radius[p.id[k]];
      p.set_density(k, material.density);
      p.v[k] *= 0.5; // take out part of the kinetic energy each expansion injects
    }
    invalidate_neighbors(m);
    cycle(m, spec.steps_per_stage);
  }
  // Locked-in stress: the expansion leaves the packing jammed, mostly far above the requested
  // isotropic stress. The walls, servo-controlled, then back off until each carries the
  // requested stress in equilibrium; shrinking the radii instead does not converge, since
  // near jamming the stress changes by orders of magnitude with a relative radius change of
  // 1e-5 and the frictionless packing creeps between rounds.
  int64_t settle = 0;
  double ratio = 1.0;
  const double target = spec.isotropic_stress;
  auto relax = [&](int64_t most) {
    for (int64_t s = 0; s < most && settle < spec.max_settle_steps; s += 50) {
      cycle(m, 50);
      settle += 50;
      ratio = unbalanced_force_ratio(m);
      if (ratio < spec.equilibrium_ratio) break;
    }
  };
  auto update_areas = [&] {
    const Vec3 e(m.walls[1].point.x() - m.walls[0].point.x(),
                 m.walls[3].point.y() - m.walls[2].point.y(),
                 m.walls[5].point.z() - m.walls[4].point.z());
    m.walls[0].area = m.walls[1].area = e.y() * e.z();
    m.walls[2].area = m.walls[3].area = e.x() * e.z();
    m.walls[4].area = m.walls[5].area = e.x() * e.y();
  };
  // The walls, servo-controlled, then carry the requested stress: the jammed packing relaxes
  // to it without the radii changing again.
  double stress = 0.0;
  relax(spec.steps_per_stage * 2);
  // A gentle servo: the packing's response lags the walls by a wave crossing; a faster one
  // overshoots into oscillation.
  const double relaxation = 0.02;
  for (Wall& w : m.walls) {
    w.servo.active = true;
    w.servo.target_stress = target;
    w.servo.relaxation = relaxation;
    w.servo.max_speed = 0.02 * spec.rmin / m.dt;
  }
  while (settle < spec.max_settle_steps) {
    relax(200);
    update_areas();
    stress = mean_wall_stress(m);
    bool each = true;
    for (const Wall& w : m.walls)
      each = each && std::abs(w.normal_stress() - target) <= spec.stress_tolerance * target;
    if (each && ratio < spec.equilibrium_ratio) break;
  }
  for (Wall& w : m.walls) w.servo.active = false, w.velocity.setZero();
  L = Vec3(m.walls[1].point.x() - m.walls[0].point.x(), m.walls[3].point.y() - m.walls[2].point.y(),
           m.walls[5].point.z() - m.walls[4].point.z());
  // The box now spans [origin, origin + L].
  const Vec3 origin(m.walls[0].point.x(), m.walls[2].point.y(), m.walls[4].point.z());
  for (Vec3& x : p.x) x -= origin;
  for (Wall& w : m.walls) w.point -= origin;
  if (report) report->box = L;
  const Vec3 box = L;
  if (progress) {
    std::ostringstream msg;
    msg << "settled after " << settle << " steps: wall stress " << stress << " Pa (target "
        << target << "), unbalanced force ratio " << ratio;
    progress(msg.str());
  }

  // Floaters carry no load: remove them.
  const std::vector<int> counts = contact_counts(m, false);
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
  for (size_t k = 0; k < p.size(); ++k) p.v[k].setZero(), p.w[k].setZero();
  p.x0 = p.x;
  m.material.contact.friction = material.contact.friction;
  rebuild_neighbors(m, true);
  m.time = 0.0;
  m.step = 0;
  m.last_build_step = 0;

  if (report) {
    report->particles = p.size();
    report->floaters_removed = removed;
    report->porosity = 1.0 - solid_volume(p) / (box.x() * box.y() * box.z());
    const std::vector<int> c = contact_counts(m, false);
    double sum = 0;
    for (int v : c) sum += v;
    report->contact_coordination = p.size() ? sum / static_cast<double>(p.size()) : 0.0;
    report->steps = static_cast<int64_t>(spec.expansion_stages) * spec.steps_per_stage + settle;
    report->unbalanced_ratio = ratio;
    report->isotropic_stress = mean_wall_stress(m);
  }
  return m;
}

} // namespace rj
