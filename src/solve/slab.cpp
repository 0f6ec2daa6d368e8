#include "solve/slab.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "solve/neighbors.hpp"

namespace rj {
namespace {

// Bytes out and in: what the slabs send each other, as plain data (Eigen's fixed-size vectors
// hold their doubles inline).
class Bytes {
public:
  template <class T> void put(const T& v) {
    const char* c = reinterpret_cast<const char*>(&v);
    data.insert(data.end(), c, c + sizeof(T));
  }
  // Elements [begin, end) of v, after their count.
  template <class T> void put_range(const std::vector<T>& v, size_t begin, size_t end) {
    put<uint64_t>(end - begin);
    const char* c = reinterpret_cast<const char*>(v.data() + begin);
    data.insert(data.end(), c, c + (end - begin) * sizeof(T));
  }
  std::vector<char> data;
};

class Reader {
public:
  explicit Reader(const std::vector<char>& d) : d_(d) {}
  template <class T> T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  // What put_range wrote, into out from index at; returns the count.
  template <class T> size_t get_into(std::vector<T>& out, size_t at) {
    const auto n = static_cast<size_t>(get<uint64_t>());
    if (at + n > out.size()) throw std::runtime_error("slab: a gathered range overruns the model");
    take(out.data() + at, n * sizeof(T));
    return n;
  }
  template <class T> std::vector<T> get_vector() {
    const auto n = static_cast<size_t>(get<uint64_t>());
    if (n > d_.size()) throw std::runtime_error("slab: a gathered message is short");
    std::vector<T> out(n);
    take(out.data(), n * sizeof(T));
    return out;
  }

private:
  void take(void* to, size_t n) {
    if (pos_ + n > d_.size()) throw std::runtime_error("slab: a gathered message is short");
    if (n > 0) std::memcpy(to, d_.data() + pos_, n);
    pos_ += n;
  }
  const std::vector<char>& d_;
  size_t pos_ = 0;
};

// The whole model without its neighbour lists, and the contact histories those lists held.
struct Gathered {
  Model whole;
  std::vector<ContactHistory> pairs, walls;
};

template <class... Arrays> void resize_all(size_t n, Arrays&... a) {
  (a.resize(n), ...);
}

Gathered gather(const Slab& s, const SlabLinks& links) {
  const Model& m = s.model;
  const Particles& p = m.particles;
  const Interactions& in = m.interactions;
  Bytes out;
  out.put<uint64_t>(s.whole_index(s.owned_begin));
  const size_t a = s.owned_begin, b = s.owned_end;
  out.put_range(p.x, a, b), out.put_range(p.v, a, b), out.put_range(p.w, a, b);
  out.put_range(p.f, a, b), out.put_range(p.t, a, b), out.put_range(p.x0, a, b);
  out.put_range(p.x_ref, a, b), out.put_range(p.r, a, b), out.put_range(p.mass, a, b);
  out.put_range(p.inertia, a, b), out.put_range(p.id, a, b), out.put_range(p.flags, a, b);
  out.put_range(p.side, a, b), out.put_range(p.joint_distance, a, b);
  // The bonds and contact histories of the pairs this slab owns (those of its particles i);
  // the others' are a neighbour's.
  std::vector<uint32_t> bond_at;
  std::vector<ParallelBond> bonds;
  for (const Pair& pair : in.pairs) {
    if (!s.owns(pair.i) || pair.bond < 0) continue;
    ParallelBond bond = m.bonds[static_cast<size_t>(pair.bond)];
    bond.i = s.whole_index(bond.i), bond.j = s.whole_index(bond.j);
    bonds.push_back(bond);
    bond_at.push_back(s.bond_index[static_cast<size_t>(pair.bond)]);
  }
  const std::vector<ContactHistory> pair_hist = pair_histories(m, s.owned_begin, s.owned_end);
  out.put_range(bond_at, 0, bond_at.size());
  out.put_range(bonds, 0, bonds.size());
  out.put_range(pair_hist, 0, pair_hist.size());
  const std::vector<ContactHistory> wall_hist = wall_histories(m); // the slab's own particles'
  out.put_range(wall_hist, 0, wall_hist.size());
  out.put_range(m.cracks, 0, m.cracks.size());
  out.put_range(s.crack_bond, 0, s.crack_bond.size());

  Gathered g;
  Model& w = g.whole;
  w.walls = m.walls;
  w.material = m.material;
  w.gravity = m.gravity;
  w.time = m.time, w.step = m.step, w.dt = m.dt, w.auto_timestep = m.auto_timestep;
  w.timestep_safety = m.timestep_safety, w.critical_dt = m.critical_dt, w.skin = m.skin;
  w.reorder = m.reorder, w.seed = m.seed, w.last_build_step = m.last_build_step;
  w.loads = s.whole_loads;
  w.cracks = s.cracks_before;
  w.interactions.block_begin = s.whole_blocks;
  w.interactions.wall_point_at_build = in.wall_point_at_build;
  Particles& wp = w.particles;
  resize_all(s.whole_particles, wp.x, wp.v, wp.w, wp.f, wp.t, wp.x0, wp.x_ref, wp.r, wp.mass,
             wp.inertia, wp.id, wp.flags, wp.side, wp.joint_distance);
  w.bonds.resize(s.whole_bonds);
  struct NewCrack {
    Crack crack;
    uint32_t bond;
  };
  std::vector<NewCrack> cracks;
  size_t particles = 0, bonds_filled = 0;
  for (const std::vector<char>& part : links.gather_all(out.data)) {
    Reader r(part);
    const auto at = static_cast<size_t>(r.get<uint64_t>());
    size_t n = r.get_into(wp.x, at);
    for (auto* array : {&wp.v, &wp.w, &wp.f, &wp.t, &wp.x0, &wp.x_ref})
      if (r.get_into(*array, at) != n) throw std::runtime_error("slab: uneven particle arrays");
    for (auto* array : {&wp.r, &wp.mass, &wp.inertia})
      if (r.get_into(*array, at) != n) throw std::runtime_error("slab: uneven particle arrays");
    if (r.get_into(wp.id, at) != n || r.get_into(wp.flags, at) != n ||
        r.get_into(wp.side, at) != n || r.get_into(wp.joint_distance, at) != n)
      throw std::runtime_error("slab: uneven particle arrays");
    particles += n;
    const auto indices = r.get_vector<uint32_t>();
    const auto got = r.get_vector<ParallelBond>();
    if (indices.size() != got.size()) throw std::runtime_error("slab: uneven bond arrays");
    for (size_t k = 0; k < got.size(); ++k) {
      if (indices[k] >= w.bonds.size()) throw std::runtime_error("slab: a bond out of range");
      w.bonds[indices[k]] = got[k];
    }
    bonds_filled += got.size();
    for (const ContactHistory& h : r.get_vector<ContactHistory>()) g.pairs.push_back(h);
    for (const ContactHistory& h : r.get_vector<ContactHistory>()) g.walls.push_back(h);
    const auto c = r.get_vector<Crack>();
    const auto c_bond = r.get_vector<uint32_t>();
    if (c.size() != c_bond.size()) throw std::runtime_error("slab: uneven crack arrays");
    for (size_t k = 0; k < c.size(); ++k) cracks.push_back({c[k], c_bond[k]});
  }
  if (particles != s.whole_particles || bonds_filled != s.whole_bonds)
    throw std::runtime_error("slab: the gathered slabs do not make up the whole model");
  // The whole model records a step's cracks in bond order, after the steps before.
  std::stable_sort(cracks.begin(), cracks.end(), [](const NewCrack& x, const NewCrack& y) {
    return std::tie(x.crack.step, x.bond) < std::tie(y.crack.step, y.bond);
  });
  for (const NewCrack& c : cracks) w.cracks.push_back(c.crack);
  return g;
}

// The positions and velocities of the particles listed, for a neighbouring slab's ghosts.
std::vector<double> motion_of(const Particles& p, const std::vector<uint32_t>& list) {
  std::vector<double> out;
  out.reserve(9 * list.size());
  for (uint32_t k : list)
    for (const Vec3* v : {&p.x[k], &p.v[k], &p.w[k]})
      out.insert(out.end(), v->data(), v->data() + 3);
  return out;
}

void set_motion(Particles& p, const std::vector<uint32_t>& list, const std::vector<double>& in) {
  if (in.size() != 9 * list.size())
    throw std::runtime_error("slab: a neighbour sent the motion of other ghosts");
  const double* d = in.data();
  for (uint32_t k : list)
    for (Vec3* v : {&p.x[k], &p.v[k], &p.w[k]}) {
      *v = Vec3(d[0], d[1], d[2]);
      d += 3;
    }
}

// Each wall's totals from every slab's wall contacts, in the whole model's order (the slabs'
// in turn, each in particle order), as the whole model's step sums its list.
void sum_every_slabs_wall_contacts(Model& m, const SlabLinks& links) {
  Bytes out;
  out.put<uint64_t>(m.interactions.wall_contacts.size());
  for (const WallContact& c : m.interactions.wall_contacts) {
    out.put(c.wall);
    out.put(c.force);
    out.put(c.stiffness);
    out.put(m.particles.v[c.particle].dot(m.walls[c.wall].normal));
  }
  for (Wall& w : m.walls) {
    w.force.setZero();
    w.contact_stiffness = 0.0;
    w.contact_speed = 0.0;
    w.contacts = 0;
  }
  for (const std::vector<char>& part : links.gather_all(out.data)) {
    Reader r(part);
    const auto n = r.get<uint64_t>();
    for (uint64_t k = 0; k < n; ++k) {
      const auto wall = r.get<uint32_t>();
      const auto force = r.get<Vec3>();
      const auto stiffness = r.get<double>();
      const auto normal_speed = r.get<double>();
      if (wall >= m.walls.size()) throw std::runtime_error("slab: a wall out of range");
      Wall& w = m.walls[wall];
      w.force -= force;
      w.contact_stiffness += stiffness;
      w.contact_speed += stiffness * normal_speed;
      w.contacts += stiffness > 0.0 ? 1 : 0;
    }
  }
  for (Wall& w : m.walls)
    if (w.contact_stiffness > 0.0) w.contact_speed /= w.contact_stiffness;
}

// The cracks of the step just taken: each bond that broke is recorded by the slab that owns
// its pair (a neighbour's pairs are computed here too, to load this slab's particles).
void keep_own_cracks(Slab& s, size_t recorded_before) {
  Model& m = s.model;
  if (m.cracks.size() == recorded_before) return;
  std::vector<Crack> fresh(m.cracks.begin() + static_cast<std::ptrdiff_t>(recorded_before),
                           m.cracks.end());
  m.cracks.resize(recorded_before);
  size_t next = 0; // the step recorded its cracks in bond order
  for (size_t k = 0; k < m.bonds.size(); ++k) {
    if (s.known_broken[k] || m.bonds[k].intact()) continue;
    s.known_broken[k] = true;
    if (next >= fresh.size()) throw std::logic_error("slab: a broken bond without its crack");
    const Crack& c = fresh[next++];
    if (!s.owns(m.bonds[k].i)) continue; // a neighbour's pair
    m.cracks.push_back(c);
    s.crack_bond.push_back(s.bond_index[k]);
  }
  if (next != fresh.size()) throw std::logic_error("slab: a crack without its broken bond");
}

} // namespace

std::vector<uint32_t> slab_starts(const Model& whole, int count) {
  const Interactions& in = whole.interactions;
  const size_t blocks = in.block_begin.size() - 1;
  // Slab r > 0 begins at an odd block, and each slab holds at least two blocks but the first.
  if (count < 1 || blocks < 2 * static_cast<size_t>(count) - 1) {
    std::ostringstream msg;
    msg << "the model has " << blocks << " layers of neighbour cells: too few for " << count
        << " slabs (at most " << (blocks + 1) / 2 << ")";
    throw std::invalid_argument(msg.str());
  }
  std::vector<double> cost(blocks + 1, 0.0); // cumulative pairs and particles
  for (size_t b = 0; b < blocks; ++b)
    cost[b + 1] = cost[b] + (in.block_pairs[b + 1] - in.block_pairs[b]) +
                  (in.block_begin[b + 1] - in.block_begin[b]);
  std::vector<uint32_t> starts;
  size_t lowest = 1;
  for (int r = 1; r < count; ++r) {
    const double share = cost[blocks] * r / count;
    size_t best = lowest;
    // The odd block nearest the share, leaving room for the slabs after it.
    const size_t highest = blocks - 2 * static_cast<size_t>(count - r) + 1;
    for (size_t b = lowest; b <= highest; b += 2)
      if (std::abs(cost[b] - share) < std::abs(cost[best] - share)) best = b;
    starts.push_back(static_cast<uint32_t>(best));
    lowest = best + 2;
  }
  return starts;
}

namespace {

// Where the slabs of the whole model lie: each one's blocks [start[r], start[r + 1]).
struct SlabPlan {
  std::vector<uint32_t> start;
  const Model& whole;

  // Slab r's own particles, [begin, end) of the whole model.
  uint32_t begin(int r) const { return whole.interactions.block_begin[start[r]]; }
  uint32_t end(int r) const { return whole.interactions.block_begin[start[r + 1]]; }
  int count() const { return static_cast<int>(start.size()) - 1; }
  // The blocks slab r holds: its own, with the ghost block on either side.
  size_t first_block(int r) const { return r > 0 ? start[r] - 1 : start[r]; }
  size_t end_block(int r) const { return r + 1 < count() ? start[r + 1] + 1 : start[r + 1]; }

  // The ghosts slab r receives from slab r - 1 and from slab r + 1, by the whole model's index
  // in increasing order: the ghost block on that side, and the far particles of pairs beyond
  // the next block that act on its own particles.
  std::pair<std::vector<uint32_t>, std::vector<uint32_t>> ghosts(int r) const {
    const Interactions& in = whole.interactions;
    std::vector<uint32_t> previous, next;
    if (r > 0)
      for (uint32_t k = in.block_begin[first_block(r)]; k < begin(r); ++k) previous.push_back(k);
    if (r + 1 < count())
      for (uint32_t k = end(r); k < in.block_begin[end_block(r)]; ++k) next.push_back(k);
    const uint32_t held_begin = in.block_begin[first_block(r)];
    const uint32_t held_end = in.block_begin[end_block(r)];
    for (size_t q = in.block_pairs.back(); q < in.pairs.size(); ++q) {
      const Pair& pair = in.pairs[q];
      for (const auto& [own, other] : {std::pair(pair.i, pair.j), std::pair(pair.j, pair.i)}) {
        if (own < begin(r) || own >= end(r) || (other >= held_begin && other < held_end)) continue;
        const bool before = other < begin(r);
        if ((before && (r == 0 || other < begin(r - 1))) ||
            (!before && (r + 1 == count() || other >= end(r + 1)))) {
          throw std::invalid_argument(
              "a pair of the model reaches beyond the next slab: use fewer slabs");
        }
        (before ? previous : next).push_back(other);
      }
    }
    for (std::vector<uint32_t>* list : {&previous, &next}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
    return {previous, next};
  }
};

} // namespace

Slab cut_slab(const Model& whole, int index, int count) {
  const Interactions& win = whole.interactions;
  if (!win.built)
    throw std::invalid_argument("cut_slab: the model's neighbour lists are not built");
  if (whole.joint || !whole.smooth_joints.empty())
    throw std::invalid_argument("a model with a joint is not decomposed into slabs yet");
  if (whole.energy.on)
    throw std::invalid_argument("a model that keeps an energy budget is not decomposed yet");
  if (index < 0 || index >= count) throw std::invalid_argument("cut_slab: no such slab");
  const size_t blocks = win.block_begin.size() - 1;
  SlabPlan plan{slab_starts(whole, count), whole};
  plan.start.insert(plan.start.begin(), 0);
  plan.start.push_back(static_cast<uint32_t>(blocks));
  const size_t g0 = plan.first_block(index), g1 = plan.end_block(index); // blocks [g0, g1)
  const size_t own_end = plan.start[index + 1]; // the ghost block after has no pairs here

  Slab s;
  s.index = index, s.count = count;
  s.whole_particles = whole.particles.size();
  s.whole_bonds = whole.bonds.size();
  s.whole_blocks = win.block_begin;
  s.whole_loads = whole.loads;
  s.cracks_before = whole.cracks;
  const uint32_t p0 = win.block_begin[g0], p1 = win.block_begin[g1];
  s.first_particle = p0;
  s.block_particles = p1 - p0;
  s.owned_begin = plan.begin(index) - p0;
  s.owned_end = plan.end(index) - p0;
  const auto [from_previous, from_next] = plan.ghosts(index);
  for (const std::vector<uint32_t>* list : {&from_previous, &from_next})
    for (uint32_t k : *list)
      if (k < p0 || k >= p1) s.far_ghosts.push_back(k);
  std::sort(s.far_ghosts.begin(), s.far_ghosts.end());
  auto local = [&](uint32_t k) {
    if (k >= p0 && k < p1) return k - p0;
    const auto at = std::lower_bound(s.far_ghosts.begin(), s.far_ghosts.end(), k);
    if (at == s.far_ghosts.end() || *at != k)
      throw std::logic_error("slab: a particle the slab does not hold");
    return s.block_particles + static_cast<uint32_t>(at - s.far_ghosts.begin());
  };
  for (uint32_t k : from_previous) s.receive_previous.push_back(local(k));
  for (uint32_t k : from_next) s.receive_next.push_back(local(k));
  // What the neighbours receive from this slab, as they list it.
  if (index > 0)
    for (uint32_t k : plan.ghosts(index - 1).second) s.send_previous.push_back(local(k));
  if (index + 1 < count)
    for (uint32_t k : plan.ghosts(index + 1).first) s.send_next.push_back(local(k));

  Model& m = s.model;
  m.walls = whole.walls;
  m.material = whole.material;
  m.gravity = whole.gravity;
  m.time = whole.time, m.step = whole.step, m.dt = whole.dt;
  m.auto_timestep = whole.auto_timestep, m.timestep_safety = whole.timestep_safety;
  m.critical_dt = whole.critical_dt, m.skin = whole.skin, m.reorder = whole.reorder;
  m.seed = whole.seed, m.last_build_step = whole.last_build_step;
  const Particles& wp = whole.particles;
  Particles& p = m.particles;
  auto part = [&](auto& to, const auto& from) {
    to.assign(from.begin() + p0, from.begin() + p1);
    for (uint32_t k : s.far_ghosts) to.push_back(from[k]);
  };
  part(p.x, wp.x), part(p.v, wp.v), part(p.w, wp.w), part(p.f, wp.f), part(p.t, wp.t);
  part(p.x0, wp.x0), part(p.x_ref, wp.x_ref), part(p.r, wp.r), part(p.mass, wp.mass);
  part(p.inertia, wp.inertia), part(p.id, wp.id), part(p.flags, wp.flags), part(p.side, wp.side);
  part(p.joint_distance, wp.joint_distance);
  for (const AppliedLoad& l : whole.loads)
    if (l.particle >= p0 && l.particle < p1) {
      AppliedLoad load = l;
      load.particle -= p0;
      m.loads.push_back(load);
    }

  // The pairs of blocks [g0, own_end), then the pairs beyond the next block that act on the
  // slab's own particles, in the whole model's order; their bonds in the whole model's order.
  Interactions& in = m.interactions;
  std::vector<uint32_t> pairs;
  for (uint32_t q = win.block_pairs[g0]; q < win.block_pairs[own_end]; ++q) pairs.push_back(q);
  const size_t block_pairs = pairs.size();
  for (size_t q = win.block_pairs.back(); q < win.pairs.size(); ++q) {
    const Pair& pair = win.pairs[q];
    if ((pair.i >= plan.begin(index) && pair.i < plan.end(index)) ||
        (pair.j >= plan.begin(index) && pair.j < plan.end(index)))
      pairs.push_back(static_cast<uint32_t>(q));
  }
  std::vector<uint32_t> bonds;
  for (uint32_t q : pairs)
    if (win.pairs[q].bond >= 0) bonds.push_back(static_cast<uint32_t>(win.pairs[q].bond));
  std::sort(bonds.begin(), bonds.end());
  s.bond_index = bonds;
  for (uint32_t k : bonds) {
    ParallelBond b = whole.bonds[k];
    b.i = local(b.i), b.j = local(b.j);
    m.bonds.push_back(b);
    s.known_broken.push_back(!b.intact());
  }
  in.pairs.reserve(pairs.size());
  for (uint32_t q : pairs) {
    Pair pair = win.pairs[q];
    pair.i = local(pair.i), pair.j = local(pair.j);
    if (pair.bond >= 0)
      pair.bond = static_cast<int32_t>(
          std::lower_bound(bonds.begin(), bonds.end(), static_cast<uint32_t>(pair.bond)) -
          bonds.begin());
    in.pairs.push_back(pair);
    in.contacts.push_back(win.contacts[q]);
  }
  const uint32_t q0 = win.block_pairs[g0];
  for (size_t b = g0; b <= g1; ++b) in.block_begin.push_back(win.block_begin[b] - p0);
  for (size_t b = g0; b <= g1; ++b)
    in.block_pairs.push_back(
        std::min(win.block_pairs[std::min(b, own_end)] - q0, static_cast<uint32_t>(block_pairs)));
  // The wall contacts of the slab's own particles (a ghost's motion is dropped).
  for (const WallContact& c : win.wall_contacts)
    if (c.particle >= plan.begin(index) && c.particle < plan.end(index)) {
      WallContact contact = c;
      contact.particle -= p0;
      in.wall_contacts.push_back(contact);
    }
  in.wall_point_at_build = win.wall_point_at_build;
  in.built = true;
  return s;
}

void step(Slab& s, const SlabLinks& links) {
  Model& m = s.model;
  // A neighbour build, when any slab's particles or a wall have moved half the skin: on the
  // whole model, as the whole model's step would build.
  Bytes stale;
  stale.put<uint8_t>(neighbors_stale(m, s.owned_begin, s.owned_end) ? 1 : 0);
  bool any = false;
  for (const std::vector<char>& flag : links.gather_all(stale.data)) any = any || flag.at(0) != 0;
  if (any) {
    Gathered g = gather(s, links);
    rebuild_neighbors(g.whole, true, std::move(g.pairs), std::move(g.walls));
    s = cut_slab(g.whole, s.index, s.count);
  }
  // The ghosts' positions and velocities after the last step, from their owners.
  const auto [from_previous, from_next] = links.swap_with_neighbours(
      motion_of(m.particles, s.send_previous), motion_of(m.particles, s.send_next));
  set_motion(m.particles, s.receive_previous, from_previous);
  set_motion(m.particles, s.receive_next, from_next);
  const size_t recorded = m.cracks.size();
  step_as_slab(m, [&](Model& model) { sum_every_slabs_wall_contacts(model, links); });
  keep_own_cracks(s, recorded);
}

void cycle(Slab& slab, const SlabLinks& links, int64_t n) {
  for (int64_t k = 0; k < n; ++k) step(slab, links);
}

Model gather_whole(const Slab& slab, const SlabLinks& links) {
  Gathered g = gather(slab, links);
  restore_neighbors(g.whole, g.pairs, g.walls);
  return std::move(g.whole);
}

} // namespace rj
