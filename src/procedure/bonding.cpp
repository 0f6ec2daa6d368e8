#include "procedure/bonding.hpp"

#include <algorithm>
#include <set>

#include "detect/neighbor_pairs.hpp"
#include "model/random.hpp"
#include "solve/neighbors.hpp"

namespace rj {

size_t install_bonds(Model& m, double gap_tolerance) {
  const Particles& p = m.particles;
  std::set<std::pair<uint32_t, uint32_t>> existing;
  for (const ParallelBond& b : m.bonds)
    existing.insert({std::min(p.id[b.i], p.id[b.j]), std::max(p.id[b.i], p.id[b.j])});
  const std::vector<IndexPair> near = neighbor_pairs(p.x, p.r, gap_tolerance);
  const ParallelBondProperties& props = m.material.bond;
  size_t made = 0;
  for (const auto& [i, j] : near) {
    const uint32_t a = std::min(p.id[i], p.id[j]), b = std::max(p.id[i], p.id[j]);
    if (existing.count({a, b})) continue;
    ParallelBond bond;
    bond.i = i;
    bond.j = j;
    Random rnd = keyed_random(m.seed, a, b);
    bond.tensile_strength = positive_normal(rnd, props.tensile_mean, props.tensile_std);
    bond.shear_strength = positive_normal(rnd, props.shear_mean, props.shear_std);
    m.bonds.push_back(bond);
    ++made;
  }
  invalidate_neighbors(m);
  return made;
}

double bond_coordination(const Model& m) {
  size_t free = 0;
  for (uint8_t f : m.particles.flags) free += (f & fixed_motion) ? 0 : 1;
  size_t intact = 0;
  for (const ParallelBond& b : m.bonds) intact += b.intact() ? 1 : 0;
  return free ? 2.0 * static_cast<double>(intact) / static_cast<double>(free) : 0.0;
}

} // namespace rj
