#include "solve/cycle.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <omp.h>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "contact/bonded_pair_lanes.hpp"
#include "joint/joint_surface.hpp"
#include "solve/clusters.hpp"
#include "solve/instruction_sets.hpp"
#include "solve/neighbors.hpp"

namespace rj {
namespace {

// Local non-viscous damping (PFC): each component of the unbalanced load loses alpha of its
// magnitude against the direction of motion.
inline Vec3 damped(const Vec3& load, const Vec3& velocity, double alpha) {
  Vec3 out = load;
  for (int d = 0; d < 3; ++d) {
    // sign(v) as arithmetic, not branches: the signs of a settling packing are a coin toss
    const double s =
        static_cast<double>(velocity[d] > 0.0) - static_cast<double>(velocity[d] < 0.0);
    out[d] -= alpha * std::abs(load[d]) * s;
  }
  return out;
}

struct BrokenBond {
  uint32_t bond; // index into the bonds, or into the smooth joints for a joint's bond
  Vec3 point, normal;
};

void update_servos(Model& m) {
  for (Wall& w : m.walls) {
    if (!w.servo.active) continue;
    const double error = w.servo.target_stress - w.normal_stress();
    // Gain from the stiffness of the wall's contacts: a stress error closes in about
    // 1/relaxation steps (PFC's servo). With no contact, approach at the speed cap.
    double speed;
    if (w.contact_stiffness > 0.0 && w.area > 0.0) {
      speed = w.servo.relaxation * error * w.area / (w.contact_stiffness * m.dt);
    } else {
      speed = error > 0.0 ? w.servo.max_speed : (error < 0.0 ? -w.servo.max_speed : 0.0);
    }
    if (w.servo.integral_gain > 0.0) {
      w.servo.drift = std::clamp(w.servo.drift + w.servo.integral_gain * speed, -w.servo.max_speed,
                                 w.servo.max_speed);
      speed += w.servo.drift;
    }
    speed += w.servo.follow * w.contact_speed;
    speed = std::clamp(speed, -w.servo.max_speed, w.servo.max_speed);
    // Moving along the normal compresses the particles.
    w.velocity = speed * w.normal;
  }
}

// What the motion of particles [a, b) did to the energy in one step (J): their kinetic
// energy after it, the work of damping and of the loads from outside, their wall contacts'.
struct MotionEnergy {
  double kinetic = 0.0, damped = 0.0, external_work = 0.0;
  ContactEnergy walls;
};

// The force-displacement updates of one step, the particle loads gathered, the motion
// integrated; with Tracked, the energy budget kept as well (m.energy).
template <bool Tracked> class Stepper {
public:
  // wall_sums: null, or the sums of a slab of a model (step_as_slab), which outlive the step.
  explicit Stepper(Model& m, const WallSums* wall_sums = nullptr)
      : m_(m), wall_sums_(wall_sums), p_(m.particles), in_(m.interactions), mat_(m.material),
        dt_(m.dt), contact_inv_ratio_(1.0 / m.material.contact.stiffness_ratio),
        bond_inv_ratio_(1.0 / m.material.bond.stiffness_ratio),
        joint_area_factor_(std::numbers::pi * m.material.bond.radius_multiplier *
                           m.material.bond.radius_multiplier),
        tan_dilation_(std::tan(m.material.smooth_joint.dilation_angle)),
        tan_bond_friction_(std::tan(m.material.bond.friction_angle)),
        walls_passed_stress_(10.0 *
                             std::max(m.material.bond.tensile_mean, m.material.bond.shear_mean)),
        frames_(m.joint != nullptr),
        block_gouge_load_(std::max<size_t>(m.interactions.block_begin.size(), 1) - 1, Vec3::Zero()),
        broken_(static_cast<size_t>(omp_get_max_threads())),
        broken_joints_(static_cast<size_t>(omp_get_max_threads())) {}

  void run() {
    const size_t n = p_.size();
    if (frames_) cluster_velocities();
    if (in_.joint_wall_triangles.size() != 2 * m_.smooth_joints.size())
      in_.joint_wall_triangles.assign(2 * m_.smooth_joints.size(), SurfaceLocator::no_hint);
    const size_t blocks = in_.block_begin.size() - 1;
    if constexpr (Tracked) {
      block_energy_.assign(blocks, ContactEnergy{});
      motion_energy_.assign(blocks, MotionEnergy{});
      loaded_before_.clear();
      for (const AppliedLoad& l : m_.loads)
        loaded_before_.push_back({p_.v[l.particle], p_.w[l.particle]});
    }
    // A block's loads are complete once the odd blocks on either side of it are done, unless
    // a leftover pair (one that reaches beyond the next block, run last) acts on one of its
    // particles. Each unit below moves its blocks while they are still in the cache, all but
    // the particles of leftover pairs, which move after those pairs. A particle moves on its
    // own loads alone, so when it moves does not change the step.
    const size_t leftovers = in_.block_pairs.back();
    late_.clear();
    for (size_t q = leftovers; q < in_.pairs.size(); ++q)
      late_.push_back(in_.pairs[q].i), late_.push_back(in_.pairs[q].j);
    std::sort(late_.begin(), late_.end());
    late_.erase(std::unique(late_.begin(), late_.end()), late_.end());
    const bool has_leftovers = leftovers < in_.pairs.size();
    // Small models run on one thread: a barrier costs more than their whole step.
    const bool parallel = n + in_.pairs.size() > 4096;
    // A block's pairs write to its own and the next block, and an even block first clears
    // the loads of both, which no other even block touches; an odd block waits for the even
    // blocks on either side of it. Each particle's loads are so summed in one order (its even
    // block's pairs before its odd block's), whichever thread ran what.
    //
    // Unit u of the step is even block 2u, then odd block 2u - 1, then the motion of blocks
    // 2u - 1 and 2u, which are complete then. Each thread takes a run of consecutive units,
    // split by their measured times, and first runs the even block of its last unit, which
    // the next thread's first unit waits for. A block's data stay with one core from step to
    // step: with the units dealt from a counter instead, rj-bench ran at 1.12e7 particle-steps
    // per second on 2 threads instead of 1.30e7.
    const size_t evens = (blocks + 1) / 2, units = blocks / 2 + 1;
    std::vector<double>& seconds = in_.unit_seconds;
    // New blocks: until measured, a unit costs its pairs and particles.
    if (seconds.size() != units) {
      seconds.assign(units, 0.0);
      for (size_t u = 0; u < units; ++u)
        for (size_t c : {2 * u - 1, 2 * u})
          if (c < blocks)
            seconds[u] += 1e-8 * (in_.block_pairs[c + 1] - in_.block_pairs[c] +
                                  in_.block_begin[c + 1] - in_.block_begin[c]);
    }
    double total = 0.0;
    for (double t : seconds) total += t;
    // The first unit of thread t of n: where the units before it have taken t/n of the time.
    auto first_unit = [&](int t, int n) {
      if (t == 0) return size_t{0};
      if (t >= n) return units;
      size_t u = 0;
      for (double before = 0.0; u < units && (before + 0.5 * seconds[u]) * n < t * total;)
        before += seconds[u++];
      return u;
    };
    std::vector<double> took(units, 0.0);
    std::vector<std::atomic<uint8_t>> even_done(evens);
#pragma omp parallel if (parallel)
    {
      const int tid = omp_get_thread_num(), threads = omp_get_num_threads();
      const size_t lo = first_unit(tid, threads), hi = first_unit(tid + 1, threads);
      const bool ahead = hi > lo && hi < units; // the last unit's even block goes first
      auto even = [&](size_t u) {
        if (u >= evens) return 0.0;
        const auto start = std::chrono::steady_clock::now();
        update_block(2 * u, true, tid);
        even_done[u].store(1, std::memory_order_release);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      };
      if (ahead) took[hi - 1] = even(hi - 1);
      for (size_t u = lo; u < hi; ++u) {
        if (!(ahead && u == hi - 1)) took[u] = even(u);
        const size_t b = 2 * u - 1; // the odd block (wraps for unit 0)
        if (u > 0) wait_for(even_done[u - 1]);
        if (u < evens) wait_for(even_done[u]);
        const auto start = std::chrono::steady_clock::now();
        if (u > 0) update_block(b, false, tid);
        for (size_t c : {b, b + 1})
          if (c < blocks) integrate(c);
        took[u] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      if (has_leftovers) {
#pragma omp barrier
#pragma omp single nowait
        {
          update_leftovers(tid);
          integrate_late();
        }
      }
    }
    // Smoothed, so that a step the system interrupted moves the split little.
    for (size_t u = 0; u < units; ++u) seconds[u] += 0.05 * (took[u] - seconds[u]);
    finish();
    free_fragments();
  }

private:
  // Spins until another thread has finished an even block (a few microseconds at most), and
  // yields the core if that thread has been preempted.
  static void wait_for(const std::atomic<uint8_t>& done) {
    for (int spins = 0; !done.load(std::memory_order_acquire); ++spins)
      if (spins > 1000) std::this_thread::yield();
  }

  // The pairs of block b; first, when clear, the loads of its particles and the next block's.
  RJ_HOT_LOOP void update_block(size_t b, bool clear, int tid) {
    const size_t blocks = in_.block_begin.size() - 1;
    if (clear) clear_loads(in_.block_begin[b], in_.block_begin[std::min(b + 2, blocks)]);
    Vec3 load = Vec3::Zero();
    ContactEnergy energy;
    const uint32_t first = in_.block_pairs[b], end = in_.block_pairs[b + 1];
    if constexpr (Tracked) {
      for (uint32_t q = first; q < end; ++q) pair_update(q, tid, load, energy);
    } else {
      // Intact bonded pairs go four at a time through the lanes. A pair that loads its
      // particles otherwise (a touching unbonded pair, a smooth joint) first lets the pairs
      // waiting for lanes go one by one, so every particle's loads are summed in the order of
      // the pairs, as the scalar loop sums them: the same bits.
      uint32_t waiting[lanes::width];
      int n = 0;
      for (uint32_t q = first; q < end; ++q) {
        const Pair& pair = in_.pairs[q];
        if (pair.joint < 0 && pair.bond >= 0 && m_.bonds[pair.bond].intact()) {
          waiting[n++] = q;
          if (n == lanes::width) {
            bonded_lanes(waiting, tid);
            n = 0;
          }
          continue;
        }
        if (pair.joint < 0 && !touching(pair.i, pair.j)) {
          in_.contacts[q].shear_force.setZero();
          continue;
        }
        for (int l = 0; l < n; ++l) pair_update(waiting[l], tid, load, energy);
        n = 0;
        pair_update(q, tid, load, energy);
      }
      for (int l = 0; l < n; ++l) pair_update(waiting[l], tid, load, energy);
    }
    block_gouge_load_[b] = load;
    if constexpr (Tracked) block_energy_[b] = energy;
  }

  // The pairs that reach beyond the next block, one after the other.
  RJ_HOT_LOOP void update_leftovers(int tid) {
    for (size_t q = in_.block_pairs.back(); q < in_.pairs.size(); ++q)
      pair_update(static_cast<uint32_t>(q), tid, leftover_gouge_load_, leftover_energy_);
  }

  // Loads of particles [a, b) before any contact acts: gravity and applied loads.
  void clear_loads(uint32_t a, uint32_t b) {
    const bool has_gravity = !m_.gravity.isZero(0.0);
    const double factor = mat_.density * 4.0 / 3.0 * std::numbers::pi;
    for (uint32_t k = a; k < b; ++k) {
      // Gravity acts on the true mass, whatever density scaling did to the inertial one.
      p_.f[k] =
          has_gravity ? Vec3(factor * p_.r[k] * p_.r[k] * p_.r[k] * m_.gravity) : Vec3::Zero();
      p_.t[k].setZero();
    }
    for (const AppliedLoad& l : m_.loads) {
      if (l.particle < a || l.particle >= b) continue;
      p_.f[l.particle] += l.force;
      p_.t[l.particle] += l.moment;
    }
  }

  // gouge_load gathers the forces of gouge grains on particles above the joint: with the
  // smooth joints' they are the load across the joint.
  // energy gathers what the update does to the energy, when Tracked.
  void pair_update(uint32_t q, int tid, Vec3& gouge_load, ContactEnergy& energy) {
    const Pair& pair = in_.pairs[q];
    const uint32_t i = pair.i, j = pair.j;
    ContactEnergy* const e = Tracked ? &energy : nullptr;
    if (pair.joint >= 0) {
      joint_update(pair, tid, e);
      return;
    }
    ParallelBond* bond = pair.bond >= 0 ? &m_.bonds[pair.bond] : nullptr;
    if (bond && !bond->intact()) bond = nullptr;
    if (!bond && !touching(i, j)) { // most unbonded pairs in the list are not touching
      in_.contacts[q].shear_force.setZero();
      return;
    }
    const ContactKinematics k = sphere_kinematics(p_.x[i], p_.r[i], p_.v[i], p_.w[i], p_.x[j],
                                                  p_.r[j], p_.v[j], p_.w[j], dt_);
    const double inv_rsum = 1.0 / (p_.r[i] + p_.r[j]);
    const double kn = mat_.contact.normal_stiffness_from(std::min(p_.r[i], p_.r[j]), inv_rsum);
    Vec3 force =
        in_.contacts[q].update(k, kn, kn * contact_inv_ratio_, mat_.contact.friction, dt_, e);
    Vec3 moment = Vec3::Zero();
    if (bond) {
      const BondSection section(mat_.bond, p_.r[i], p_.r[j], inv_rsum, bond_inv_ratio_);
      const ParallelBond::Load load = bond->update(k, section, mat_.bond, dt_, e);
      force += load.force;
      moment = load.moment;
      if (!bond->intact())
        broken_[tid].push_back(
            {static_cast<uint32_t>(pair.bond), k.point_from_i(p_.x[i]), k.normal});
    }
    if (!bond && ((p_.flags[i] ^ p_.flags[j]) & gouge)) { // one gouge grain, one not
      if (p_.side[i] > 0 && !(p_.flags[i] & gouge))
        gouge_load -= force;
      else if (p_.side[j] > 0 && !(p_.flags[j] & gouge))
        gouge_load += force;
    }
    p_.f[j] += force;
    p_.f[i] -= force;
    const Vec3 nf = k.normal_cross(force);
    p_.t[j] += moment - k.arm_j * nf;
    p_.t[i] -= moment + k.arm_i * nf;
  }

  bool touching(uint32_t i, uint32_t j) const {
    const double reach = p_.r[i] + p_.r[j];
    return (p_.x[j] - p_.x[i]).squaredNorm() < reach * reach;
  }

  // Four intact bonded pairs (ordinary contacts with a parallel bond) at once, pair_update's
  // work lane by lane; the loads are added pair after pair in the pairs' order.
  void bonded_lanes(const uint32_t* pairs, int tid) {
    using namespace lanes;
    BondedPairs in;
    for (int l = 0; l < width; ++l) {
      const Pair& pair = in_.pairs[pairs[l]];
      const uint32_t i = pair.i, j = pair.j;
      put(in.xi, l, p_.x[i]), put(in.vi, l, p_.v[i]), put(in.wi, l, p_.w[i]), in.ri[l] = p_.r[i];
      put(in.xj, l, p_.x[j]), put(in.vj, l, p_.v[j]), put(in.wj, l, p_.w[j]), in.rj[l] = p_.r[j];
      put(in.contact_shear, l, in_.contacts[pairs[l]].shear_force);
      const ParallelBond& b = m_.bonds[pair.bond];
      in.bond.normal_force[l] = b.normal_force, in.bond.twist_moment[l] = b.twist_moment;
      put(in.bond.shear_force, l, b.shear_force), put(in.bond.bending_moment, l, b.bending_moment);
      in.bond.tensile_strength[l] = b.tensile_strength;
      in.bond.shear_strength[l] = b.shear_strength;
    }
    const BondedPairsStep out = advance(in, mat_.contact, contact_inv_ratio_, mat_.bond,
                                        bond_inv_ratio_, tan_bond_friction_, dt_);
    const Kinematics& k = out.k;
    const Lane3 nf = k.normal_cross(out.force);
    const Lane3 on_j = out.load.moment - k.arm_j * nf, on_i = out.load.moment + k.arm_i * nf;
    for (int l = 0; l < width; ++l) {
      const Pair& pair = in_.pairs[pairs[l]];
      const uint32_t i = pair.i, j = pair.j;
      in_.contacts[pairs[l]].shear_force = get(in.contact_shear, l);
      ParallelBond& b = m_.bonds[pair.bond];
      b.normal_force = in.bond.normal_force[l], b.twist_moment = in.bond.twist_moment[l];
      b.shear_force = get(in.bond.shear_force, l);
      b.bending_moment = get(in.bond.bending_moment, l);
      if (out.load.tension[l] | out.load.shear[l]) {
        b.broken = out.load.tension[l] ? CrackMode::tension : CrackMode::shear;
        const Vec3 normal = get(k.normal, l);
        broken_[tid].push_back(
            {static_cast<uint32_t>(pair.bond), Vec3(p_.x[i] + k.arm_i[l] * normal), normal});
      }
      const Vec3 f = get(out.force, l);
      p_.f[j] += f;
      p_.f[i] -= f;
      p_.t[j] += get(on_j, l);
      p_.t[i] -= get(on_i, l);
    }
  }

  // Whether particle k belongs to a fragment too small to carry a wall: fewer grains (by mass)
  // than wall_grains, bonded together. A carried piece of wall moves with its grains but does
  // not turn with them, and a small fragment turns fast: measured from its piece of wall, the
  // overlap made energy from nothing (at 40 MPa on the breakable saw-tooth, 12% of the walls'
  // work with fragments of up to 3 grains carrying walls, 2% up to 10, 1.6% up to 30).
  static constexpr double wall_grains = 30.0;
  bool in_small_fragment(uint32_t k) const {
    const uint32_t c = in_.cluster[k];
    return c != Interactions::no_cluster && in_.cluster_mass[c] < wall_grains * p_.mass[k];
  }

  // A smooth joint of a gouge grain, or of a grain of a fragment too small to carry a wall.
  // The grain carries no wall (it broke off the one it carried), so the joint acts along the
  // spheres' centre line, on their overlap beyond the depth they overlapped by when the grain
  // broke free less the joint's own overlap then (SmoothJoint::gouge_offset, set at the first
  // such step): the force goes on from what it was, and depends on the spheres' distance
  // alone, so it does no work around a closed path. The walls' geometry, applied to a grain
  // that has moved off its place on them, would press it with the height of another part of
  // the surface; the spheres' whole overlap, which a smooth joint lets grow to a good part of
  // a radius, would throw it out.
  void gouge_joint_update(SmoothJoint& sj, uint32_t i, uint32_t j, const Vec3& d, const Vec3& dv,
                          double area, ContactEnergy* e) {
    const double dist = std::sqrt(d.squaredNorm());
    const double spheres = p_.r[i] + p_.r[j] - dist; // the spheres' overlap
    if (sj.gouge_offset < 0.0)                       // the first step since the grain broke free
      sj.gouge_offset =
          std::max(0.0, spheres - sj.normal_force / (mat_.smooth_joint.normal_stiffness * area));
    const double overlap = spheres - sj.gouge_offset;
    if (overlap <= 0.0) {
      // As the spheres part, the depth follows them down: coming back, they meet at once,
      // and once apart the pair is an ordinary contact.
      sj.gouge_offset = std::max(0.0, spheres);
      sj.separate();
      return;
    }
    sj.turn_to(d / dist);
    sj.overlap = overlap;
    const Vec3 force =
        sj.update(overlap, dv - dv.dot(sj.normal) * sj.normal, area, mat_.smooth_joint, e);
    sj.edge_force.setZero();
    p_.f[j] += force;
    p_.f[i] -= force;
  }

  // A pair across the joint: a smooth joint between the two walls that its particles carry.
  // Each particle carries the piece of the joint surface next to it, as it was at insertion,
  // moved with the particle since (x - x0). At the contact point c, the wall of the lower
  // particle stands at height z_lo = s(c - u_lo) + u_lo.z and that of the upper at
  // z_up = s(c - u_up) + u_up.z (s the surface's height over a plan position, u = x - x0):
  // the walls interpenetrate by z_lo - z_up along the vertical, which is
  // (z_lo - z_up) n.z along the normal n of the facets in contact (the mean of the two walls'
  // facet normals there). On a plane this is today's (u_lo - u_up).n exactly; on a rough
  // surface it follows both walls past every apex, where a normal frozen at the first touch
  // would extend a facet's plane for ever.
  void joint_update(const Pair& pair, int tid, ContactEnergy* e) {
    SmoothJoint& sj = m_.smooth_joints[pair.joint];
    const uint32_t i = pair.i, j = pair.j;
    const Vec3 d = p_.x[j] - p_.x[i];
    const double rmin = std::min(p_.r[i], p_.r[j]);
    const double full_area = joint_area_factor_ * rmin * rmin;
    const Vec3 dv = (p_.v[j] - p_.v[i]) * dt_;
    if (((p_.flags[i] | p_.flags[j]) & gouge) || in_small_fragment(i) || in_small_fragment(j) ||
        sj.gouge_offset >= 0.0) {
      gouge_joint_update(sj, i, j, d, dv, full_area, e);
      return;
    }
    const bool i_lower = p_.side[i] < p_.side[j];
    const uint32_t lo = i_lower ? i : j, up = i_lower ? j : i;
    const Vec3 u_lo = p_.x[lo] - p_.x0[lo], u_up = p_.x[up] - p_.x0[up];
    const Vec3 slid = u_up - u_lo;
    double area = full_area;
    double ramp_slope = 0.0; // -dA/d|d| on the ramp (m)
    Vec3 centre_line = Vec3::Zero();
    if (!sj.bonded) {
      // An unbonded joint acts while its spheres are within the walls' reach of each other
      // and, with a dilation angle, the opening that the roughness below the particle scale
      // holds between the walls (at most tan(psi) times the walls' slide).
      const double reach =
          p_.r[i] + p_.r[j] + SmoothJoint::wall_reach * rmin + tan_dilation_ * slid.norm();
      const double d2 = d.squaredNorm();
      if (d2 >= reach * reach) {
        sj.separate();
        return;
      }
      // The area grows from zero over the first tenth of min(R) inside that reach: a joint at
      // its edge would otherwise switch on and off from step to step. (A smoothstep ramp,
      // whose push below would start and end at zero, steepened the saw-tooth's climb to
      // 16.8 deg.)
      const double dist = std::sqrt(d2), ramp = SmoothJoint::area_ramp * rmin;
      if (reach - dist < ramp) {
        area *= (reach - dist) / ramp;
        ramp_slope = full_area / ramp;
        centre_line = d / dist;
      }
    }
    // On the ramp the joint's energy 1/2 kn A(|d|) dn^2 grows as the spheres close in, so the
    // joint also pushes them apart along their centre line by 1/2 kn dn^2 |dA/d|d||: without
    // it, spheres that close in along the joint and leave it along its normal would gain
    // energy from nothing.
    auto act = [&](Vec3 force) {
      sj.edge_force.setZero();
      if (ramp_slope > 0.0 && sj.normal_force > 0.0 && area > 0.0) {
        const double fn_per_area = sj.normal_force / area; // kn dn
        sj.edge_force =
            (0.5 * fn_per_area * fn_per_area / mat_.smooth_joint.normal_stiffness * ramp_slope) *
            centre_line;
        force += sj.edge_force;
      }
      p_.f[j] += force;
      p_.f[i] -= force;
    };
    // The contact point divides the centre line as the surface did at insertion.
    const double di = p_.joint_distance[i], dj = p_.joint_distance[j];
    const Vec3 c = p_.x[i] + (di + dj > 0.0 ? di / (di + dj) : 0.5) * d;
    uint32_t* const found = &in_.joint_wall_triangles[2 * static_cast<size_t>(pair.joint)];
    const JointSurface::Point wall_lo = m_.joint->at(c - u_lo, found[0]),
                              wall_up = m_.joint->at(c - u_up, found[1]);
    if (!std::isfinite(wall_lo.z) || !std::isfinite(wall_up.z)) { // over a hole: no walls
      sj.separate();
      return;
    }
    const Vec3 up_normal = (wall_lo.normal + wall_up.normal).normalized();
    const double overlap = ((wall_lo.z + u_lo.z()) - (wall_up.z + u_up.z())) * up_normal.z();
    if (!sj.bonded && overlap * mat_.smooth_joint.normal_stiffness > walls_passed_stress_) {
      // The walls have passed through each other (a block sank into crushed rock that was
      // squeezed out): what the two grains meet is no longer the joint, and the walls' overlap
      // would press them with that depth. From now on they meet along their centre line.
      gouge_joint_update(sj, i, j, d, dv, full_area, e);
      return;
    }
    sj.turn_to(i_lower ? up_normal : Vec3(-up_normal));
    // Sub-particle roughness: the joint opens by tan(psi) times the walls' slide.
    sj.dilation = tan_dilation_ * (slid - slid.dot(up_normal) * up_normal).norm();
    sj.overlap = overlap;
    const Vec3 shear = dv - dv.dot(sj.normal) * sj.normal;
    const bool was_bonded = sj.bonded;
    act(sj.update(overlap, shear, area, mat_.smooth_joint, e));
    if (was_bonded && !sj.bonded)
      broken_joints_[tid].push_back({static_cast<uint32_t>(pair.joint), c, sj.normal});
  }

  // Ball-wall contact of one particle with one wall, added to the particle's loads.
  void wall_update(WallContact& c, ContactEnergy* e) {
    const Wall& wall = m_.walls[c.wall];
    const uint32_t k = c.particle;
    ContactKinematics kin;
    const Wall::Touch touch = wall.touch(p_.x[k]);
    kin.normal = touch.normal; // from the wall (body i) to the particle (body j)
    const double d = touch.distance;
    kin.gap = d - p_.r[k];
    kin.arm_i = 0.0;
    kin.arm_j = p_.r[k];
    kin.velocity = p_.v[k] - p_.r[k] * p_.w[k].cross(kin.normal) - wall.velocity;
    kin.spin = p_.w[k];
    kin.turn = 0.5 * p_.w[k].dot(kin.normal) * dt_ * kin.normal;
    const bool touching = kin.gap < 0.0 && d > -p_.r[k] && touch.reachable;
    if (!touching) kin.gap = 1.0; // beside a jaw or behind the wall: no contact
    const double kn = wall.stiffness_factor * mat_.contact.wall_normal_stiffness(p_.r[k]);
    c.force = c.contact.update(kin, kn, kn / mat_.contact.stiffness_ratio, wall.friction, dt_, e);
    c.stiffness = touching ? kn : 0.0;
    p_.f[k] += c.force;
    p_.t[k] -= kin.arm_j * kin.normal_cross(c.force);
  }

  // The particles of a block: wall contacts (found from the first by search, so each
  // particle's are added in list order), then the motion.
  RJ_HOT_LOOP void integrate(size_t block) {
    const size_t a = in_.block_begin[block], b = in_.block_begin[block + 1];
    auto& wc = in_.wall_contacts;
    auto c = std::lower_bound(wc.begin(), wc.end(), static_cast<uint32_t>(a),
                              [](const WallContact& w, uint32_t k) { return w.particle < k; });
    auto late = std::lower_bound(late_.begin(), late_.end(), static_cast<uint32_t>(a));
    MotionEnergy energy;
    for (size_t k = a; k < b; ++k) {
      if (late != late_.end() && *late == k) { // moves after the leftover pairs
        ++late;
        while (c != wc.end() && c->particle == k) ++c;
        continue;
      }
      if constexpr (!Tracked) {
        // A particle's wall contacts load it alone, so the four particles' contacts may all
        // go before their motion: in a shear box a sixth of the particles are in reach of a wall,
        // and many runs of four hold one.
        if (k + lanes::width <= b && (late == late_.end() || *late >= k + lanes::width) &&
            !((p_.flags[k] | p_.flags[k + 1] | p_.flags[k + 2] | p_.flags[k + 3]) & fixed_motion)) {
          for (; c != wc.end() && c->particle < k + lanes::width; ++c) wall_update(*c, nullptr);
          move_four(k, mat_.damping);
          k += lanes::width - 1;
          continue;
        }
      }
      move(k, c, energy);
    }
    if constexpr (Tracked) motion_energy_[block] = energy;
  }

  // The particles of the leftover pairs, once those are done.
  void integrate_late() {
    auto c = in_.wall_contacts.begin();
    MotionEnergy energy;
    for (uint32_t k : late_) {
      c = std::lower_bound(c, in_.wall_contacts.end(), k,
                           [](const WallContact& w, uint32_t k) { return w.particle < k; });
      move(k, c, energy);
    }
    if constexpr (Tracked) late_energy_ = energy;
  }

  // Particle k's wall contacts (from c on, which it leaves past them) and its motion over
  // the step.
  void move(size_t k, std::vector<WallContact>::iterator& c, MotionEnergy& energy) {
    ContactEnergy* const e = Tracked ? &energy.walls : nullptr;
    for (; c != in_.wall_contacts.end() && c->particle == k; ++c) wall_update(*c, e);
    if (p_.flags[k] & fixed_motion) {
      // Prescribed motion does work against the loads that resist it.
      if constexpr (Tracked)
        energy.external_work -=
            (p_.f[k] - weight(k)).dot(p_.v[k]) * dt_ + p_.t[k].dot(p_.w[k]) * dt_;
      p_.x[k] += p_.v[k] * dt_;
      return;
    }
    const double alpha = mat_.damping;
    const uint32_t cluster = frames_ ? in_.cluster[k] : Interactions::no_cluster;
    const Vec3 relative = cluster == Interactions::no_cluster
                              ? p_.v[k]
                              : Vec3(p_.v[k] - in_.cluster_velocity[cluster]);
    const Vec3 force = damped(p_.f[k], relative, alpha);
    const Vec3 moment = damped(p_.t[k], p_.w[k], alpha);
    if constexpr (Tracked) {
      // Over the step the particle moves at the mean of its half-step velocities: the work
      // of a load over it is the load times that mean, times dt (leapfrog).
      const Vec3 v_mean = p_.v[k] + 0.5 * force * (dt_ / p_.mass[k]);
      const Vec3 w_mean = p_.w[k] + 0.5 * moment * (dt_ / p_.inertia[k]);
      energy.damped -= ((force - p_.f[k]).dot(v_mean) + (moment - p_.t[k]).dot(w_mean)) * dt_;
      energy.external_work += weight(k).dot(v_mean) * dt_;
    }
    p_.v[k] += force * (dt_ / p_.mass[k]);
    p_.w[k] += moment * (dt_ / p_.inertia[k]);
    p_.x[k] += p_.v[k] * dt_;
    if constexpr (Tracked)
      energy.kinetic +=
          0.5 * (p_.mass[k] * p_.v[k].squaredNorm() + p_.inertia[k] * p_.w[k].squaredNorm());
  }

  // The motion of integrate() for particles k to k + 3, once their wall contacts have loaded
  // them, when none has its motion prescribed, on their twelve coordinates at once: a vector array
  // holds each particle's x, y, z after one another, so four particles' are three lanes, and each
  // particle's dt/m and dt/I is spread over its three coordinates. Each coordinate takes the
  // operations the scalar loop gives it, in the same order.
  void move_four(size_t k, double alpha) {
    using namespace lanes;
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    constexpr int n = 3; // lanes of 4 coordinates
    auto load = [k](const std::vector<Vec3>& from, Lane(&to)[n]) {
      std::memcpy(to, from[k].data(), sizeof(to));
    };
    auto store = [k](const Lane(&from)[n], std::vector<Vec3>& to) {
      std::memcpy(to[k].data(), from, sizeof(from));
    };
    Lane f[n], t[n], v[n], w[n], x[n], frame[n];
    load(p_.f, f), load(p_.t, t), load(p_.v, v), load(p_.w, w), load(p_.x, x);
    // dt/m and dt/I once per particle (a division each: they dominated the motion), then
    // spread over the particle's three coordinates.
    Lane mass, inertia;
    for (int l = 0; l < width; ++l) mass[l] = p_.mass[k + l], inertia[l] = p_.inertia[k + l];
    const Lane dt_per_mass = splat(dt_) / mass, dt_per_inertia = splat(dt_) / inertia;
    const Mask spread[n] = {{0, 0, 0, 1}, {1, 1, 2, 2}, {2, 3, 3, 3}};
    Lane per_mass[n], per_inertia[n];
    for (int l = 0; l < n; ++l) {
      per_mass[l] = __builtin_shuffle(dt_per_mass, spread[l]);
      per_inertia[l] = __builtin_shuffle(dt_per_inertia, spread[l]);
    }
    double frames[n * width] = {};
    if (frames_)
      for (int l = 0; l < width; ++l)
        if (const uint32_t c = in_.cluster[k + l]; c != Interactions::no_cluster)
          std::memcpy(frames + 3 * l, in_.cluster_velocity[c].data(), 3 * sizeof(double));
    std::memcpy(frame, frames, sizeof(frame));
    // damped(): sign(v) as arithmetic, each load's component less alpha of its magnitude.
    auto sign = [](const Lane& u) {
      return select(u > 0.0, splat(1.0), splat(0.0)) - select(u < 0.0, splat(1.0), splat(0.0));
    };
    for (int l = 0; l < n; ++l) {
      const Lane force = f[l] - alpha * abs(f[l]) * sign(v[l] - frame[l]);
      const Lane moment = t[l] - alpha * abs(t[l]) * sign(w[l]);
      v[l] = v[l] + force * per_mass[l];
      w[l] = w[l] + moment * per_inertia[l];
      x[l] = x[l] + v[l] * dt_;
    }
    store(v, p_.v), store(w, p_.w), store(x, p_.x);
  }

  // Gravity on particle k's true mass (N).
  Vec3 weight(size_t k) const {
    const double r = p_.r[k];
    return mat_.density * 4.0 / 3.0 * std::numbers::pi * r * r * r * m_.gravity;
  }

  // Adds the step to the energy budget: the sums in block order, so the same
  // whatever the thread count; the walls' work from their forces and the velocities that move
  // them this step.
  void account_energy() {
    ContactEnergy contacts = leftover_energy_;
    for (const ContactEnergy& b : block_energy_) contacts += b;
    double kinetic = 0.0, damped = 0.0, work = 0.0;
    auto add = [&](const MotionEnergy& c) {
      contacts += c.walls;
      kinetic += c.kinetic;
      damped += c.damped;
      work += c.external_work;
    };
    for (const MotionEnergy& c : motion_energy_) add(c);
    add(late_energy_);
    for (size_t l = 0; l < m_.loads.size(); ++l) {
      const AppliedLoad& load = m_.loads[l];
      if (p_.flags[load.particle] & fixed_motion) continue;
      const auto& [v, w] = loaded_before_[l];
      work += (load.force.dot(0.5 * (v + p_.v[load.particle])) +
               load.moment.dot(0.5 * (w + p_.w[load.particle]))) *
              dt_;
    }
    for (const Wall& w : m_.walls) work -= w.force.dot(w.velocity) * dt_;
    EnergyLedger& ledger = m_.energy;
    if (!ledger.started) {
      ledger.restart();
      ledger.started = true;
      ledger.kinetic_start = kinetic;
      ledger.strain_start = contacts.strain;
    } else {
      ledger.boundary_work += work;
      ledger.friction += contacts.slip;
      ledger.bond_breakage += contacts.breakage;
      ledger.damping += damped;
    }
    ledger.kinetic = kinetic;
    ledger.strain = contacts.strain;
  }

  void finish() {
    // Summed in block order: the same whatever the thread count.
    m_.gouge_load_on_upper = leftover_gouge_load_;
    for (const Vec3& l : block_gouge_load_) m_.gouge_load_on_upper += l;
    if (wall_sums_) {
      (*wall_sums_)(m_); // a slab of a model: every slab's contacts, in their order
    } else {
      for (Wall& w : m_.walls) {
        w.force.setZero();
        w.contact_stiffness = 0.0;
        w.contact_speed = 0.0;
        w.contacts = 0;
      }
      // Sums in the fixed order of the contact list.
      for (const WallContact& c : in_.wall_contacts) {
        Wall& w = m_.walls[c.wall];
        w.force -= c.force;
        w.contact_stiffness += c.stiffness;
        w.contact_speed += c.stiffness * p_.v[c.particle].dot(w.normal);
        w.contacts += c.stiffness > 0.0 ? 1 : 0;
      }
      for (Wall& w : m_.walls)
        if (w.contact_stiffness > 0.0) w.contact_speed /= w.contact_stiffness;
    }
    update_servos(m_);
    if constexpr (Tracked) account_energy();
    for (Wall& w : m_.walls) w.point += w.velocity * dt_;

    // Cracks in bond order (parallel bonds, then the joints' bonds), so the record does not
    // depend on which thread found them.
    record_cracks(broken_, [&](uint32_t k) {
      const ParallelBond& b = m_.bonds[k];
      return std::tuple(b.i, b.j, b.broken, false);
    });
    record_cracks(broken_joints_, [&](uint32_t k) {
      const SmoothJoint& sj = m_.smooth_joints[k];
      return std::tuple(sj.i, sj.j, sj.broken, true);
    });
    for (const auto& list : broken_)
      if (!list.empty()) in_.clusters_current = false;
    m_.time += dt_;
    ++m_.step;
  }

  // Each bond cluster's mass-weighted mean velocity, summed in particle order (so the same
  // whatever the thread count). The frames of a jointed specimen: its blocks move as wholes.
  void cluster_velocities() {
    if (!in_.clusters_current) label_clusters(m_);
    std::vector<Vec3>& momentum = in_.cluster_velocity;
    std::vector<double>& mass = in_.cluster_mass;
    // By label; only the labels in use are cleared and read (a handful: the blocks and their
    // fragments), not one entry per particle.
    momentum.resize(p_.size());
    mass.resize(p_.size());
    for (uint32_t c : in_.cluster_labels) {
      momentum[c].setZero();
      mass[c] = 0.0;
    }
    for (size_t k = 0; k < p_.size(); ++k) {
      const uint32_t c = in_.cluster[k];
      if (c == Interactions::no_cluster) continue;
      momentum[c] += p_.mass[k] * p_.v[k];
      mass[c] += p_.mass[k];
    }
    for (uint32_t c : in_.cluster_labels)
      if (mass[c] > 0.0) momentum[c] /= mass[c];
  }

  // A particle of a jointed specimen that has just lost its last bond (parallel bond or bonded
  // smooth joint) becomes gouge: every contact it makes from then on is an ordinary contact
  // with friction, and having no bonds it is damped in the absolute frame. The smooth joints
  // it has act on until its spheres part: a smooth joint lets the spheres of the two sides
  // overlap deeply as they slide past each other, and as contacts those overlaps would blow
  // the grains apart. A fragment of several grains still bonded together stays a wall.
  void free_fragments() {
    std::vector<uint32_t> candidates;
    auto ends_of = [&](const std::vector<std::vector<BrokenBond>>& per_thread, bool joint) {
      for (const auto& list : per_thread)
        for (const BrokenBond& b : list) {
          const uint32_t i = joint ? m_.smooth_joints[b.bond].i : m_.bonds[b.bond].i;
          const uint32_t j = joint ? m_.smooth_joints[b.bond].j : m_.bonds[b.bond].j;
          for (uint32_t k : {i, j})
            if (p_.side[k] != 0 && !(p_.flags[k] & gouge)) candidates.push_back(k);
        }
    };
    ends_of(broken_, false);
    ends_of(broken_joints_, true);
    if (candidates.empty()) return;
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::vector<bool> bonded(candidates.size(), false);
    auto mark = [&](uint32_t k) {
      const auto it = std::lower_bound(candidates.begin(), candidates.end(), k);
      if (it != candidates.end() && *it == k) bonded[it - candidates.begin()] = true;
    };
    for (const ParallelBond& b : m_.bonds)
      if (b.intact()) {
        mark(b.i);
        mark(b.j);
      }
    for (const SmoothJoint& sj : m_.smooth_joints)
      if (sj.bonded) {
        mark(sj.i);
        mark(sj.j);
      }
    for (size_t c = 0; c < candidates.size(); ++c)
      if (!bonded[c]) p_.flags[candidates[c]] |= gouge;
  }

  // ends(index) gives the broken link's particles, mode and whether it lies on the joint.
  template <class Ends>
  void record_cracks(const std::vector<std::vector<BrokenBond>>& per_thread, const Ends& ends) {
    std::vector<BrokenBond> all;
    for (const auto& list : per_thread) all.insert(all.end(), list.begin(), list.end());
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.bond < y.bond; });
    for (const BrokenBond& b : all) {
      const auto [i, j, mode, on_joint] = ends(b.bond);
      Crack crack;
      crack.position = b.point;
      crack.normal = b.normal;
      crack.time = m_.time + dt_;
      crack.step = m_.step + 1;
      crack.size = mat_.bond.radius_multiplier * std::min(p_.r[i], p_.r[j]);
      crack.id_i = p_.id[i];
      crack.id_j = p_.id[j];
      crack.mode = mode;
      crack.on_joint = on_joint;
      m_.cracks.push_back(crack);
    }
  }

  Model& m_;
  const WallSums* wall_sums_;
  Particles& p_;
  Interactions& in_;
  const Material& mat_;
  const double dt_;
  const double contact_inv_ratio_, bond_inv_ratio_;
  const double joint_area_factor_; // smooth-joint area / min(R1,R2)^2
  const double tan_dilation_;      // tan(psi) of the smooth joints
  const double tan_bond_friction_; // tan(phi) of the Coulomb bonds
  // Pa: a joint whose walls' overlap would press with more than ten times the cement's
  // strength has walls that passed through each other, not walls in contact
  const double walls_passed_stress_;
  const bool frames_;                  // damping in the bond clusters' frames (a jointed specimen)
  std::vector<Vec3> block_gouge_load_; // by block of particles
  Vec3 leftover_gouge_load_ = Vec3::Zero();
  // Energy of the step, when Tracked: by block, of the pairs and of the motion.
  std::vector<ContactEnergy> block_energy_;
  ContactEnergy leftover_energy_;
  std::vector<MotionEnergy> motion_energy_;
  MotionEnergy late_energy_;   // of the particles of leftover pairs
  std::vector<uint32_t> late_; // the particles of leftover pairs, sorted: moved after them
  std::vector<std::pair<Vec3, Vec3>> loaded_before_; // v and w of the loaded particles
  std::vector<std::vector<BrokenBond>> broken_, broken_joints_;
};

} // namespace

void step(Model& m) {
  update_neighbors(m);
  if (m.energy.on)
    Stepper<true>(m).run();
  else
    Stepper<false>(m).run();
}

void step_as_slab(Model& m, const WallSums& wall_sums) {
  if (m.energy.on) throw std::invalid_argument("a slab of a model keeps no energy budget");
  Stepper<false>(m, &wall_sums).run();
}

void cycle(Model& m, int64_t n) {
  for (int64_t s = 0; s < n; ++s) step(m);
}

} // namespace rj
