#include "solve/neighbors.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "detect/neighbor_pairs.hpp"
#include "solve/timestep.hpp"

namespace rj {
namespace {

// Histories are keyed by particle ids, which survive reordering; the stored force is the
// one on the particle with the larger id.
struct PairHistory {
  uint64_t key;
  Vec3 shear_force;
};

uint64_t id_key(uint32_t a, uint32_t b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

std::vector<PairHistory> save_pair_histories(const Model& m) {
  std::vector<PairHistory> h;
  const Interactions& in = m.interactions;
  const auto& id = m.particles.id;
  for (size_t k = 0; k < in.pairs.size(); ++k) {
    const Vec3& fs = in.contacts[k].shear_force;
    if (fs.isZero(0.0)) continue;
    const uint32_t a = id[in.pairs[k].i], b = id[in.pairs[k].j];
    h.push_back({id_key(a, b), b > a ? fs : Vec3(-fs)});
  }
  std::sort(h.begin(), h.end(), [](const auto& x, const auto& y) { return x.key < y.key; });
  return h;
}

struct WallHistory {
  uint64_t key; // particle id, wall
  Vec3 shear_force;
};

std::vector<WallHistory> save_wall_histories(const Model& m) {
  std::vector<WallHistory> h;
  for (const WallContact& w : m.interactions.wall_contacts) {
    if (w.contact.shear_force.isZero(0.0)) continue;
    h.push_back({(static_cast<uint64_t>(m.particles.id[w.particle]) << 32) | w.wall,
                 w.contact.shear_force});
  }
  std::sort(h.begin(), h.end(), [](const auto& x, const auto& y) { return x.key < y.key; });
  return h;
}

void reorder_particles(Model& m, double cell) {
  Particles& p = m.particles;
  const std::vector<uint32_t> order = spatial_order(p.x, cell);
  std::vector<uint32_t> new_index(order.size());
  for (uint32_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
  p.permute(order);
  for (ParallelBond& b : m.bonds) {
    b.i = new_index[b.i];
    b.j = new_index[b.j];
    if (b.i > b.j) b.swap_ends();
  }
  for (AppliedLoad& l : m.loads) l.particle = new_index[l.particle];
}

// Greedy edge colouring in pair order: each pair takes the lowest colour free at both ends.
// Colour 63 collects what does not fit in 63 colours and is run by one thread.
std::vector<uint8_t> color_pairs(const std::vector<Pair>& pairs, size_t particles) {
  constexpr int serial_color = 63;
  std::vector<uint64_t> used(particles, 0);
  std::vector<uint8_t> color(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const uint64_t busy = used[pairs[k].i] | used[pairs[k].j] | (uint64_t{1} << serial_color);
    const int c = busy == ~uint64_t{0} ? serial_color : std::countr_one(busy);
    color[k] = static_cast<uint8_t>(c);
    if (c != serial_color) {
      used[pairs[k].i] |= uint64_t{1} << c;
      used[pairs[k].j] |= uint64_t{1} << c;
    }
  }
  return color;
}

} // namespace

double default_skin(const Particles& p) {
  if (p.size() == 0) return 0.0;
  return 0.2 * *std::min_element(p.r.begin(), p.r.end());
}

void rebuild_neighbors(Model& m, bool reorder_now) {
  Particles& p = m.particles;
  Interactions& in = m.interactions;
  const std::vector<PairHistory> pair_hist = save_pair_histories(m);
  const std::vector<WallHistory> wall_hist = save_wall_histories(m);
  if (m.skin <= 0.0) m.skin = default_skin(p);
  const double skin = m.skin;
  if (p.size() > 0 && reorder_now && m.reorder) {
    const double rmax = *std::max_element(p.r.begin(), p.r.end());
    reorder_particles(m, 2.0 * rmax + skin);
  }
  p.x_ref = p.x;

  // Pairs: every near pair, and every bond whatever the distance (so a bond is always
  // computed, and broken bonds keep the pair set a function of the bond list alone).
  std::vector<IndexPair> near = neighbor_pairs(p.x, p.r, skin);
  std::vector<std::pair<IndexPair, int32_t>> bonded(m.bonds.size());
  for (size_t b = 0; b < m.bonds.size(); ++b) {
    if (m.bonds[b].i > m.bonds[b].j) m.bonds[b].swap_ends();
    bonded[b] = {{m.bonds[b].i, m.bonds[b].j}, static_cast<int32_t>(b)};
  }
  std::sort(bonded.begin(), bonded.end());
  std::vector<Pair> merged;
  merged.reserve(near.size() + bonded.size());
  size_t a = 0, b = 0;
  while (a < near.size() || b < bonded.size()) {
    if (b == bonded.size() || (a < near.size() && near[a] < bonded[b].first)) {
      merged.push_back({near[a].first, near[a].second, -1});
      ++a;
    } else {
      if (a < near.size() && near[a] == bonded[b].first) ++a;
      if (!merged.empty() && merged.back().i == bonded[b].first.first &&
          merged.back().j == bonded[b].first.second)
        throw std::runtime_error("two bonds join the same pair of particles");
      merged.push_back({bonded[b].first.first, bonded[b].first.second, bonded[b].second});
      ++b;
    }
  }

  // Colour, then order by colour (stable, so (i, j) order holds within a colour).
  const std::vector<uint8_t> color = color_pairs(merged, p.size());
  std::vector<uint32_t> start(65, 0);
  for (uint8_t c : color) ++start[c + 1];
  for (int c = 0; c < 64; ++c) start[c + 1] += start[c];
  in.pairs.assign(merged.size(), Pair{});
  in.contacts.assign(merged.size(), LinearContact{});
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < merged.size(); ++k) {
    const uint32_t slot = fill[color[k]]++;
    in.pairs[slot] = merged[k];
    if (!pair_hist.empty()) {
      const uint32_t ia = p.id[merged[k].i], ib = p.id[merged[k].j];
      const uint64_t key = id_key(ia, ib);
      auto it = std::lower_bound(pair_hist.begin(), pair_hist.end(), key,
                                 [](const PairHistory& h, uint64_t k2) { return h.key < k2; });
      if (it != pair_hist.end() && it->key == key)
        in.contacts[slot].shear_force = ib > ia ? it->shear_force : Vec3(-it->shear_force);
    }
  }
  in.color_begin = start;

  // Wall contacts: particles within the skin of a wall, ranked per particle for colouring.
  std::vector<WallContact> wc;
  for (uint32_t k = 0; k < p.size(); ++k) {
    for (uint32_t w = 0; w < m.walls.size(); ++w) {
      const Wall& wall = m.walls[w];
      const double d = wall.distance(p.x[k]);
      if (d < p.r[k] + skin && d > -p.r[k] && wall.covers(p.x[k], p.r[k] + skin)) {
        WallContact c{k, w, LinearContact{}, Vec3::Zero(), 0.0};
        const uint64_t key = (static_cast<uint64_t>(p.id[k]) << 32) | w;
        auto it = std::lower_bound(wall_hist.begin(), wall_hist.end(), key,
                                   [](const WallHistory& h, uint64_t k2) { return h.key < k2; });
        if (it != wall_hist.end() && it->key == key) c.contact.shear_force = it->shear_force;
        wc.push_back(c);
      }
    }
  }
  std::vector<uint32_t> rank(wc.size(), 0);
  uint32_t max_rank = 0;
  for (size_t k = 1; k < wc.size(); ++k) {
    if (wc[k].particle == wc[k - 1].particle) rank[k] = rank[k - 1] + 1;
    max_rank = std::max(max_rank, rank[k]);
  }
  in.wall_rank_begin.assign(wc.empty() ? 1 : max_rank + 2, 0);
  for (uint32_t r : rank) ++in.wall_rank_begin[r + 1];
  for (size_t r = 1; r < in.wall_rank_begin.size(); ++r)
    in.wall_rank_begin[r] += in.wall_rank_begin[r - 1];
  in.wall_contacts.assign(wc.size(), WallContact{});
  std::vector<uint32_t> wfill(in.wall_rank_begin.begin(), in.wall_rank_begin.end() - 1);
  for (size_t k = 0; k < wc.size(); ++k) in.wall_contacts[wfill[rank[k]]++] = wc[k];

  in.wall_point_at_build.clear();
  for (const Wall& w : m.walls) in.wall_point_at_build.push_back(w.point);
  in.built = true;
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

bool update_neighbors(Model& m) {
  Interactions& in = m.interactions;
  bool stale = !in.built;
  if (!stale) {
    const double limit = 0.25 * m.skin * m.skin;
    double moved = 0.0;
    const Particles& p = m.particles;
#pragma omp parallel for reduction(max : moved) schedule(static) if (p.size() > 4096)
    for (size_t k = 0; k < p.size(); ++k) moved = std::max(moved, (p.x[k] - p.x_ref[k]).squaredNorm());
    // Walls move too: a wall that has travelled half the skin may meet particles not listed.
    if (in.wall_point_at_build.size() != m.walls.size()) {
      stale = true;
    } else {
      for (size_t w = 0; w < m.walls.size(); ++w)
        moved = std::max(moved, (m.walls[w].point - in.wall_point_at_build[w]).squaredNorm());
    }
    stale = stale || moved > limit;
  }
  if (!stale) return false;
  rebuild_neighbors(m, true);
  return true;
}

void invalidate_neighbors(Model& m) { m.interactions.built = false; }

} // namespace rj
