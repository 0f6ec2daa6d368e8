#include "solve/balance.hpp"

#include <numbers>

namespace rj {

double unbalanced_force_ratio(const Model& m) {
  const Particles& p = m.particles;
  const Interactions& in = m.interactions;
  double unbalanced = 0.0;
  size_t free = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    if (p.flags[k] & fixed_motion) continue;
    unbalanced += p.f[k].norm();
    ++free;
  }
  double contact = 0.0;
  size_t touching = 0;
  for (size_t q = 0; q < in.pairs.size(); ++q) {
    const Pair& pr = in.pairs[q];
    const double overlap = p.r[pr.i] + p.r[pr.j] - (p.x[pr.j] - p.x[pr.i]).norm();
    double f = 0.0;
    if (overlap > 0.0) f += m.material.contact.normal_stiffness(p.r[pr.i], p.r[pr.j]) * overlap;
    if (pr.bond >= 0 && m.bonds[pr.bond].intact())
      f += std::abs(m.bonds[pr.bond].normal_force) + m.bonds[pr.bond].shear_force.norm();
    if (f > 0.0) {
      contact += f;
      ++touching;
    }
  }
  for (const WallContact& w : in.wall_contacts) {
    if (w.stiffness > 0.0) {
      contact += w.force.norm();
      ++touching;
    }
  }
  if (touching == 0 || free == 0) return 0.0;
  return (unbalanced / static_cast<double>(free)) / (contact / static_cast<double>(touching));
}

std::vector<int> contact_counts(const Model& m, bool count_bonds) {
  const Particles& p = m.particles;
  const Interactions& in = m.interactions;
  std::vector<int> count(p.size(), 0);
  for (const Pair& pr : in.pairs) {
    const double overlap = p.r[pr.i] + p.r[pr.j] - (p.x[pr.j] - p.x[pr.i]).norm();
    const bool bonded = count_bonds && pr.bond >= 0 && m.bonds[pr.bond].intact();
    if (overlap > 0.0 || bonded) {
      ++count[pr.i];
      ++count[pr.j];
    }
  }
  for (const WallContact& w : in.wall_contacts) {
    const Wall& wall = m.walls[w.wall];
    if (wall.distance(p.x[w.particle]) < p.r[w.particle] && wall.covers(p.x[w.particle]))
      ++count[w.particle];
  }
  return count;
}

double solid_volume(const Particles& p) {
  double v = 0.0;
  for (double r : p.r) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

} // namespace rj
