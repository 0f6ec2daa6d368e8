#include "solve/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "detect/neighbor_pairs.hpp"
#include "joint/joint_surface.hpp"
#include "solve/timestep.hpp"

namespace rj {
namespace {

uint64_t id_key(uint32_t a, uint32_t b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

const ContactHistory* find_history(const std::vector<ContactHistory>& h, uint64_t key) {
  auto it = std::lower_bound(h.begin(), h.end(), key,
                             [](const ContactHistory& x, uint64_t k) { return x.key < k; });
  return it != h.end() && it->key == key ? &*it : nullptr;
}

void sort_histories(std::vector<ContactHistory>& h) {
  std::sort(h.begin(), h.end(), [](const auto& x, const auto& y) { return x.key < y.key; });
}

void reorder_particles(Model& m, double cell) {
  Particles& p = m.particles;
  const SpatialOrder sorted = spatial_order(p.x, cell);
  std::vector<uint32_t> new_index(sorted.order.size());
  for (uint32_t k = 0; k < sorted.order.size(); ++k) new_index[sorted.order[k]] = k;
  p.permute(sorted.order);
  for (ParallelBond& b : m.bonds) {
    b.i = new_index[b.i];
    b.j = new_index[b.j];
    if (b.i > b.j) b.swap_ends();
  }
  // The pair loop meets the bonds in the pairs' (i, j) order: held in that order, they stream
  // through the cache instead of being fetched from wherever the last numbering left them.
  std::sort(m.bonds.begin(), m.bonds.end(), [](const ParallelBond& x, const ParallelBond& y) {
    return std::tie(x.i, x.j) < std::tie(y.i, y.j);
  });
  for (SmoothJoint& sj : m.smooth_joints) {
    sj.i = new_index[sj.i];
    sj.j = new_index[sj.j];
    if (sj.i > sj.j) sj.swap_ends();
  }
  for (AppliedLoad& l : m.loads) l.particle = new_index[l.particle];
  m.interactions.block_begin = sorted.layer_begin;
}

// Blocks of consecutive indices when the particles are not in layers.
std::vector<uint32_t> fixed_blocks(size_t n) {
  constexpr size_t block = 2048;
  std::vector<uint32_t> b;
  for (size_t k = 0; k < n; k += block) b.push_back(static_cast<uint32_t>(k));
  b.push_back(static_cast<uint32_t>(n));
  return b;
}

bool valid_blocks(const std::vector<uint32_t>& b, size_t n) {
  if (b.size() < 2 || b.front() != 0 || b.back() != n) return false;
  for (size_t k = 1; k < b.size(); ++k)
    if (b[k] < b[k - 1]) return false;
  return true;
}

bool across_joint(const Particles& p, uint32_t i, uint32_t j) {
  return p.side[i] != 0 && p.side[j] != 0 && p.side[i] != p.side[j];
}

// Unbonded smooth joints act while their spheres are no farther apart than the walls' reach
// (SmoothJoint::wall_reach) and, with a dilation angle, tan(psi) times their walls' slide
// (solve/cycle.cpp): the pairs across the joint are listed that far too, among the particles
// that carry the joint's walls (their spheres within a radius of the surface at insertion).
void add_joint_reach_pairs(const Model& m, std::vector<IndexPair>& near) {
  if (!m.joint) return;
  const double tan_psi = std::tan(m.material.smooth_joint.dilation_angle);
  const Particles& p = m.particles;
  std::vector<uint32_t> wall;
  double moved = 0.0; // a pair's slide is at most the sum of its particles' displacements
  double rmax = 0.0;
  for (uint32_t k = 0; k < p.size(); ++k) {
    if (p.side[k] == 0 || p.joint_distance[k] > 2.0 * p.r[k]) continue;
    wall.push_back(k);
    moved = std::max(moved, (p.x_ref[k] - p.x0[k]).norm());
    rmax = std::max(rmax, p.r[k]);
  }
  const double extra = SmoothJoint::wall_reach * rmax + 2.0 * moved * tan_psi;
  if (wall.empty() || !(extra > 0.0)) return;
  std::vector<Vec3> x;
  std::vector<double> r;
  for (uint32_t k : wall) x.push_back(p.x_ref[k]), r.push_back(p.r[k]);
  const size_t before = near.size();
  for (const auto& [a, b] : neighbor_pairs(x, r, m.skin + extra)) {
    const uint32_t i = wall[a], j = wall[b];
    if (p.side[i] != p.side[j]) near.emplace_back(std::min(i, j), std::max(i, j));
  }
  if (near.size() == before) return;
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
}

// Every pair across the joint becomes a smooth joint: the one it already was (found by the
// particles' ids), or, unless one is gouge, a new one with the surface's normal there, its
// forces starting from zero. Unbonded joints that are no longer neighbours are forgotten; the list
// stays in the order of the particles' ids, so it does not depend on how particles were numbered.
void assign_smooth_joints(Model& m, std::vector<Pair>& pairs) {
  const Particles& p = m.particles;
  std::vector<std::pair<uint64_t, uint32_t>> known(m.smooth_joints.size());
  for (size_t k = 0; k < m.smooth_joints.size(); ++k)
    known[k] = {id_key(p.id[m.smooth_joints[k].i], p.id[m.smooth_joints[k].j]),
                static_cast<uint32_t>(k)};
  std::sort(known.begin(), known.end());
  struct Entry {
    uint64_t key;
    uint32_t pair;
    SmoothJoint joint;
  };
  std::vector<Entry> found;
  for (uint32_t q = 0; q < pairs.size(); ++q) {
    const Pair& pair = pairs[q];
    if (!across_joint(p, pair.i, pair.j)) continue;
    if (pair.bond >= 0)
      throw std::runtime_error("a parallel bond crosses the joint (it should be a smooth joint)");
    const uint64_t key = id_key(p.id[pair.i], p.id[pair.j]);
    auto it = std::lower_bound(known.begin(), known.end(), std::make_pair(key, 0u));
    if (it != known.end() && it->first == key) {
      found.push_back({key, q, m.smooth_joints[it->second]});
      continue;
    }
    // A gouge grain meets the other side by ordinary contacts (solve/cycle.cpp).
    if ((p.flags[pair.i] | p.flags[pair.j]) & gouge) continue;
    if (!m.joint)
      throw std::runtime_error(
          "particles lie on both sides of a joint, but the model has no joint surface");
    // The surface moves with the lower block: look it up in that block's original frame.
    const bool i_lower = p.side[pair.i] < p.side[pair.j];
    const uint32_t lo = i_lower ? pair.i : pair.j, up = i_lower ? pair.j : pair.i;
    const Vec3 shift = p.x[lo] - p.x0[lo];
    const Vec3 up_normal = m.joint->normal_between(p.x0[lo], p.x[up] - shift);
    SmoothJoint sj;
    sj.i = pair.i;
    sj.j = pair.j;
    sj.normal = i_lower ? up_normal : Vec3(-up_normal);
    found.push_back({key, q, sj});
  }
  std::sort(found.begin(), found.end(),
            [](const Entry& x, const Entry& y) { return x.key < y.key; });
  m.smooth_joints.clear();
  for (const Entry& e : found) {
    pairs[e.pair].joint = static_cast<int32_t>(m.smooth_joints.size());
    m.smooth_joints.push_back(e.joint);
  }
}

// The pair list (near pairs at the last build's positions, and every bond), grouped by
// blocks, and the wall contacts at the last build's wall positions; histories applied.
void build_lists(Model& m, const std::vector<ContactHistory>& pair_hist,
                 const std::vector<ContactHistory>& wall_hist) {
  Particles& p = m.particles;
  Interactions& in = m.interactions;
  const double skin = m.skin;

  // Pairs: every near pair, and every bond and bonded smooth joint whatever the distance (so
  // a bond is always computed, and broken bonds keep the pair set a function of the bond
  // list alone).
  std::vector<IndexPair> near = neighbor_pairs(p.x_ref, p.r, skin);
  add_joint_reach_pairs(m, near);
  struct Link {
    IndexPair ends;
    int32_t bond, joint;
    bool operator<(const Link& o) const { return ends < o.ends; }
  };
  std::vector<Link> links;
  links.reserve(m.bonds.size());
  for (size_t b = 0; b < m.bonds.size(); ++b) {
    if (m.bonds[b].i > m.bonds[b].j) m.bonds[b].swap_ends();
    links.push_back({{m.bonds[b].i, m.bonds[b].j}, static_cast<int32_t>(b), -1});
  }
  for (size_t k = 0; k < m.smooth_joints.size(); ++k) {
    SmoothJoint& sj = m.smooth_joints[k];
    if (sj.i > sj.j) sj.swap_ends();
    if (sj.bonded) links.push_back({{sj.i, sj.j}, -1, static_cast<int32_t>(k)});
  }
  std::sort(links.begin(), links.end());
  std::vector<Pair> merged;
  merged.reserve(near.size() + links.size());
  size_t a = 0, b = 0;
  while (a < near.size() || b < links.size()) {
    if (b == links.size() || (a < near.size() && near[a] < links[b].ends)) {
      merged.push_back({near[a].first, near[a].second, -1, -1});
      ++a;
    } else {
      if (a < near.size() && near[a] == links[b].ends) ++a;
      if (!merged.empty() && merged.back().i == links[b].ends.first &&
          merged.back().j == links[b].ends.second)
        throw std::runtime_error("two bonds join the same pair of particles");
      merged.push_back({links[b].ends.first, links[b].ends.second, links[b].bond, -1});
      ++b;
    }
  }
  assign_smooth_joints(m, merged);

  // Group pairs by the block of i; pairs reaching beyond the next block go last.
  if (!valid_blocks(in.block_begin, p.size())) in.block_begin = fixed_blocks(p.size());
  const size_t blocks = in.block_begin.size() - 1;
  std::vector<uint32_t> block_of(p.size());
  for (size_t blk = 0; blk < blocks; ++blk)
    for (uint32_t k = in.block_begin[blk]; k < in.block_begin[blk + 1]; ++k) block_of[k] = blk;
  std::vector<uint32_t> start(blocks + 2, 0); // group `blocks` holds the leftovers
  std::vector<uint32_t> group(merged.size());
  for (size_t k = 0; k < merged.size(); ++k) {
    const uint32_t bi = block_of[merged[k].i], bj = block_of[merged[k].j];
    group[k] = bj - bi <= 1 ? bi : static_cast<uint32_t>(blocks);
    ++start[group[k] + 1];
  }
  for (size_t blk = 0; blk <= blocks; ++blk) start[blk + 1] += start[blk];
  in.pairs.assign(merged.size(), Pair{});
  in.contacts.assign(merged.size(), LinearContact{});
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < merged.size(); ++k) {
    const uint32_t slot = fill[group[k]]++;
    in.pairs[slot] = merged[k];
    const uint32_t ia = p.id[merged[k].i], ib = p.id[merged[k].j];
    if (const ContactHistory* h = find_history(pair_hist, id_key(ia, ib)))
      in.contacts[slot].shear_force = ib > ia ? h->shear_force : Vec3(-h->shear_force);
  }
  start.pop_back();
  in.block_pairs = start;

  // Wall contacts: particles within the skin of a wall, in particle order.
  in.wall_contacts.clear();
  for (uint32_t k = 0; k < p.size(); ++k) {
    for (uint32_t w = 0; w < m.walls.size(); ++w) {
      Wall wall = m.walls[w];
      wall.point = in.wall_point_at_build[w];
      // A finite wall is a plate, met from either face (Wall::touch).
      const double d = wall.distance(p.x_ref[k]);
      const double behind = wall.finite && !wall.curved() ? p.r[k] + skin : p.r[k];
      if (d < p.r[k] + skin && d > -behind && wall.covers(p.x_ref[k], p.r[k] + skin)) {
        WallContact c{k, w, LinearContact{}, Vec3::Zero(), 0.0};
        if (const ContactHistory* h =
                find_history(wall_hist, (static_cast<uint64_t>(p.id[k]) << 32) | w))
          c.contact.shear_force = h->shear_force;
        in.wall_contacts.push_back(c);
      }
    }
  }
  in.built = true;
}

} // namespace

std::vector<ContactHistory> pair_histories(const Model& m) {
  return pair_histories(m, 0, static_cast<uint32_t>(m.particles.size()));
}

std::vector<ContactHistory> pair_histories(const Model& m, uint32_t i_begin, uint32_t i_end) {
  std::vector<ContactHistory> h;
  const Interactions& in = m.interactions;
  const auto& id = m.particles.id;
  for (size_t k = 0; k < in.pairs.size(); ++k) {
    if (in.pairs[k].i < i_begin || in.pairs[k].i >= i_end) continue;
    const Vec3& fs = in.contacts[k].shear_force;
    if (fs.isZero(0.0)) continue;
    const uint32_t a = id[in.pairs[k].i], b = id[in.pairs[k].j];
    h.push_back({id_key(a, b), b > a ? fs : Vec3(-fs)});
  }
  sort_histories(h);
  return h;
}

std::vector<ContactHistory> wall_histories(const Model& m) {
  std::vector<ContactHistory> h;
  for (const WallContact& w : m.interactions.wall_contacts) {
    if (w.contact.shear_force.isZero(0.0)) continue;
    h.push_back({(static_cast<uint64_t>(m.particles.id[w.particle]) << 32) | w.wall,
                 w.contact.shear_force});
  }
  sort_histories(h);
  return h;
}

double default_skin(const Particles& p) {
  if (p.size() == 0) return 0.0;
  return 0.2 * *std::min_element(p.r.begin(), p.r.end());
}

void rebuild_neighbors(Model& m, bool reorder_now) {
  const Particles& p = m.particles;
  const Interactions& in = m.interactions;
  // Histories of a stale list whose indices no longer match the particles are dropped.
  const bool lists_match =
      in.built || in.pairs.empty() ||
      std::all_of(in.pairs.begin(), in.pairs.end(), [&](const Pair& q) { return q.j < p.size(); });
  if (!lists_match) {
    rebuild_neighbors(m, reorder_now, {}, {});
    return;
  }
  std::vector<ContactHistory> pair_hist = pair_histories(m), wall_hist = wall_histories(m);
  rebuild_neighbors(m, reorder_now, std::move(pair_hist), std::move(wall_hist));
}

void rebuild_neighbors(Model& m, bool reorder_now, std::vector<ContactHistory> pair_hist,
                       std::vector<ContactHistory> wall_hist) {
  Particles& p = m.particles;
  Interactions& in = m.interactions;
  sort_histories(pair_hist);
  sort_histories(wall_hist);
  if (m.skin <= 0.0) m.skin = default_skin(p);
  if (p.size() > 0 && reorder_now && m.reorder) {
    const double rmax = *std::max_element(p.r.begin(), p.r.end());
    reorder_particles(m, 2.0 * rmax + m.skin);
  }
  p.x_ref = p.x;
  in.clusters_current = false; // the particles may have been renumbered
  in.wall_point_at_build.clear();
  for (const Wall& w : m.walls) in.wall_point_at_build.push_back(w.point);
  build_lists(m, pair_hist, wall_hist);

  m.last_build_step = m.step;
  m.critical_dt = critical_timestep(m);
  if (m.auto_timestep) {
    m.dt = automatic_timestep(m);
  } else if (m.dt > m.critical_dt) {
    std::ostringstream msg;
    msg << "the time step " << m.dt << " s now exceeds the critical time step " << m.critical_dt
        << " s (new contacts stiffened the model): use a smaller or the automatic step";
    throw std::runtime_error(msg.str());
  }
}

void restore_neighbors(Model& m, const std::vector<ContactHistory>& pairs,
                       const std::vector<ContactHistory>& walls) {
  if (m.interactions.wall_point_at_build.size() != m.walls.size())
    throw std::runtime_error("state: the wall positions of the last neighbour build are missing");
  std::vector<ContactHistory> p = pairs, w = walls;
  sort_histories(p);
  sort_histories(w);
  build_lists(m, p, w);
}

bool neighbors_stale(const Model& m, uint32_t begin, uint32_t end) {
  const Interactions& in = m.interactions;
  if (!in.built || in.wall_point_at_build.size() != m.walls.size()) return true;
  const double limit = 0.25 * m.skin * m.skin;
  double moved = 0.0;
  const Particles& p = m.particles;
#pragma omp parallel for reduction(max : moved) schedule(static) if (end - begin > 4096)
  for (size_t k = begin; k < end; ++k) moved = std::max(moved, (p.x[k] - p.x_ref[k]).squaredNorm());
  // Walls move too: a wall that has travelled half the skin may meet particles not listed.
  for (size_t w = 0; w < m.walls.size(); ++w)
    moved = std::max(moved, (m.walls[w].point - in.wall_point_at_build[w]).squaredNorm());
  return moved > limit;
}

bool update_neighbors(Model& m) {
  if (!neighbors_stale(m, 0, static_cast<uint32_t>(m.particles.size()))) return false;
  rebuild_neighbors(m, true);
  return true;
}

void invalidate_neighbors(Model& m) {
  m.interactions.built = false;
  m.interactions.clusters_current = false;
}

} // namespace rj
