#include "solve/timestep.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "solve/neighbors.hpp"

namespace rj {
namespace {

struct Stiffness {
  std::vector<double> trans, rot;
};

Stiffness particle_stiffness(const Model& m) {
  const Particles& p = m.particles;
  const Interactions& in = m.interactions;
  const LinearContactProperties& c = m.material.contact;
  Stiffness s{std::vector<double>(p.size(), 0.0), std::vector<double>(p.size(), 0.0)};
  auto add_pair = [&](uint32_t i, uint32_t j, double kn, double ks) {
    s.trans[i] += kn + ks;
    s.trans[j] += kn + ks;
    s.rot[i] += ks * p.r[i] * p.r[i];
    s.rot[j] += ks * p.r[j] * p.r[j];
  };
  const SmoothJointProperties& sj = m.material.smooth_joint;
  const double lambda = m.material.bond.radius_multiplier;
  for (const Pair& q : in.pairs) {
    if (q.joint >= 0) {
      // A smooth joint carries no moment: translation only.
      const double rb = lambda * std::min(p.r[q.i], p.r[q.j]);
      const double area = std::numbers::pi * rb * rb;
      s.trans[q.i] += (sj.normal_stiffness + sj.shear_stiffness) * area;
      s.trans[q.j] += (sj.normal_stiffness + sj.shear_stiffness) * area;
      continue;
    }
    const double kn = c.normal_stiffness(p.r[q.i], p.r[q.j]);
    add_pair(q.i, q.j, kn, kn / c.stiffness_ratio);
    // Every bond is a pair: summed in the pairs' order, the stiffnesses do not depend on the
    // order the bonds are stored in (the neighbour build sorts them).
    if (q.bond < 0 || !m.bonds[q.bond].intact()) continue;
    const BondSection sec(m.material.bond, p.r[q.i], p.r[q.j]);
    add_pair(q.i, q.j, sec.kn * sec.area, sec.ks * sec.area);
    const double bend = sec.kn * sec.inertia + sec.ks * sec.polar;
    s.rot[q.i] += bend;
    s.rot[q.j] += bend;
  }
  for (const WallContact& w : in.wall_contacts) {
    const double kn = c.wall_normal_stiffness(p.r[w.particle]);
    s.trans[w.particle] += kn + kn / c.stiffness_ratio;
    s.rot[w.particle] += kn / c.stiffness_ratio * p.r[w.particle] * p.r[w.particle];
  }
  return s;
}

} // namespace

double critical_timestep(const Model& m) {
  const Particles& p = m.particles;
  const Stiffness s = particle_stiffness(m);
  double dt = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < p.size(); ++k) {
    if (p.flags[k] & fixed_motion) continue;
    if (s.trans[k] > 0.0) dt = std::min(dt, std::sqrt(p.mass[k] / s.trans[k]));
    if (s.rot[k] > 0.0) dt = std::min(dt, std::sqrt(p.inertia[k] / s.rot[k]));
  }
  return dt;
}

double unconstrained_timestep(const Model& m) {
  const Particles& p = m.particles;
  const LinearContactProperties& c = m.material.contact;
  double dt = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < p.size(); ++k) {
    const double kn = c.normal_stiffness(p.r[k], p.r[k]);
    if (kn > 0.0) dt = std::min(dt, std::sqrt(p.mass[k] / (kn + kn / c.stiffness_ratio)));
  }
  return dt;
}

void set_timestep(Model& m, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("time step must be a positive number of seconds");
  update_neighbors(m);
  const double crit = critical_timestep(m);
  if (dt > crit) {
    std::ostringstream msg;
    msg << "time step " << dt << " s exceeds the critical time step " << crit
        << " s of this model (use at most " << crit << " s, or the automatic step)";
    throw std::invalid_argument(msg.str());
  }
  m.auto_timestep = false;
  m.dt = dt;
  m.critical_dt = crit;
}

void scale_density(Model& m, double dt) {
  update_neighbors(m);
  Particles& p = m.particles;
  const Stiffness s = particle_stiffness(m);
  const double target = dt / m.timestep_safety;
  for (size_t k = 0; k < p.size(); ++k) {
    p.mass[k] = std::max(p.mass[k], s.trans[k] * target * target);
    p.inertia[k] = std::max(p.inertia[k], s.rot[k] * target * target);
  }
  m.critical_dt = critical_timestep(m);
  if (m.auto_timestep) m.dt = automatic_timestep(m);
}

} // namespace rj

namespace rj {

double automatic_timestep(const Model& m) {
  const double crit = std::isfinite(m.critical_dt) ? m.critical_dt : unconstrained_timestep(m);
  return m.timestep_safety * crit;
}

} // namespace rj
