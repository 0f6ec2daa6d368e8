#include "solve/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <omp.h>
#include <vector>

#include "solve/neighbors.hpp"

namespace rj {
namespace {

// Local non-viscous damping (PFC): each component of the unbalanced load loses alpha of its
// magnitude against the direction of motion.
inline Vec3 damped(const Vec3& load, const Vec3& velocity, double alpha) {
  Vec3 out = load;
  for (int d = 0; d < 3; ++d) {
    const double s = velocity[d] > 0.0 ? 1.0 : (velocity[d] < 0.0 ? -1.0 : 0.0);
    out[d] -= alpha * std::abs(load[d]) * s;
  }
  return out;
}

struct BrokenBond {
  uint32_t bond;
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
    speed = std::clamp(speed, -w.servo.max_speed, w.servo.max_speed);
    // Moving along the normal compresses the particles.
    w.velocity = speed * w.normal;
  }
}

// The force-displacement updates of one step, the particle loads gathered, the motion
// integrated.
class Stepper {
public:
  explicit Stepper(Model& m)
      : m_(m), p_(m.particles), in_(m.interactions), mat_(m.material), dt_(m.dt),
        broken_(static_cast<size_t>(omp_get_max_threads())) {}

  void run() {
    const size_t n = p_.size();
    const size_t blocks = in_.block_begin.size() - 1;
    const bool has_leftovers = in_.block_pairs.back() < in_.pairs.size();
    // Small models run on one thread: a barrier costs more than their whole step.
    const bool parallel = n + in_.pairs.size() > 4096;
#pragma omp parallel if (parallel)
    {
      const int tid = omp_get_thread_num();
      clear_loads();
      // Even blocks, then odd blocks: a block's pairs write to its own and the next block.
      for (size_t parity = 0; parity < 2; ++parity) {
#pragma omp for schedule(dynamic, 1)
        for (size_t b = parity; b < blocks; b += 2)
          for (uint32_t q = in_.block_pairs[b]; q < in_.block_pairs[b + 1]; ++q) pair_update(q, tid);
      }
      if (has_leftovers) {
#pragma omp single
        for (size_t q = in_.block_pairs.back(); q < in_.pairs.size(); ++q)
          pair_update(static_cast<uint32_t>(q), tid);
      }
      integrate(tid);
    }
    finish();
  }

private:
  void clear_loads() {
    const bool has_gravity = !m_.gravity.isZero(0.0);
    const double factor = mat_.density * 4.0 / 3.0 * std::numbers::pi;
#pragma omp for schedule(static)
    for (size_t k = 0; k < p_.size(); ++k) {
      // Gravity acts on the true mass, whatever density scaling did to the inertial one.
      p_.f[k] = has_gravity ? Vec3(factor * p_.r[k] * p_.r[k] * p_.r[k] * m_.gravity) : Vec3::Zero();
      p_.t[k].setZero();
    }
#pragma omp single
    for (const AppliedLoad& l : m_.loads) {
      p_.f[l.particle] += l.force;
      p_.t[l.particle] += l.moment;
    }
  }

  void pair_update(uint32_t q, int tid) {
    const Pair& pair = in_.pairs[q];
    const uint32_t i = pair.i, j = pair.j;
    ParallelBond* bond = pair.bond >= 0 ? &m_.bonds[pair.bond] : nullptr;
    if (bond && !bond->intact()) bond = nullptr;
    if (!bond) {
      // Most unbonded pairs in the list are not touching: test that first.
      const double reach = p_.r[i] + p_.r[j];
      if ((p_.x[j] - p_.x[i]).squaredNorm() >= reach * reach) {
        in_.contacts[q].shear_force.setZero();
        return;
      }
    }
    const ContactKinematics k = sphere_kinematics(p_.x[i], p_.r[i], p_.v[i], p_.w[i], p_.x[j],
                                                  p_.r[j], p_.v[j], p_.w[j], dt_);
    const double kn = mat_.contact.normal_stiffness(p_.r[i], p_.r[j]);
    Vec3 force = in_.contacts[q].update(k, kn, kn / mat_.contact.stiffness_ratio,
                                        mat_.contact.friction, dt_);
    Vec3 moment = Vec3::Zero();
    if (bond) {
      const BondSection section(mat_.bond, p_.r[i], p_.r[j]);
      const ParallelBond::Load load = bond->update(k, section, mat_.bond, dt_);
      force += load.force;
      moment = load.moment;
      if (!bond->intact())
        broken_[tid].push_back({static_cast<uint32_t>(pair.bond), k.point, k.normal});
    }
    p_.f[j] += force;
    p_.f[i] -= force;
    p_.t[j] += k.arm_j.cross(force) + moment;
    p_.t[i] -= k.arm_i.cross(force) + moment;
  }

  // Ball-wall contact of one particle with one wall, added to the particle's loads.
  void wall_update(WallContact& c) {
    const Wall& wall = m_.walls[c.wall];
    const uint32_t k = c.particle;
    ContactKinematics kin;
    kin.normal = wall.normal; // from the wall (body i) to the particle (body j)
    const double d = wall.distance(p_.x[k]);
    kin.gap = d - p_.r[k];
    kin.arm_j = -p_.r[k] * wall.normal;
    kin.arm_i = Vec3::Zero();
    kin.point = p_.x[k] + kin.arm_j;
    kin.velocity = p_.v[k] + p_.w[k].cross(kin.arm_j) - wall.velocity;
    kin.spin = p_.w[k];
    kin.turn = 0.5 * p_.w[k].dot(wall.normal) * dt_ * wall.normal;
    const bool touching = kin.gap < 0.0 && d > -p_.r[k] && wall.covers(p_.x[k]);
    if (!touching) kin.gap = 1.0; // beside the rectangle or behind the wall: no contact
    const double kn = mat_.contact.wall_normal_stiffness(p_.r[k]);
    c.force = c.contact.update(kin, kn, kn / mat_.contact.stiffness_ratio, wall.friction, dt_);
    c.stiffness = touching ? kn : 0.0;
    p_.f[k] += c.force;
    p_.t[k] += kin.arm_j.cross(c.force);
  }

  void integrate(int tid) {
    // Fixed chunks of particles per thread, each finding its first wall contact by search:
    // a particle's wall contacts are then always added in list order.
    const size_t n = p_.size();
    const int threads = omp_get_num_threads();
    const size_t a = n * tid / threads, b = n * (tid + 1) / threads;
    auto& wc = in_.wall_contacts;
    auto c = std::lower_bound(wc.begin(), wc.end(), static_cast<uint32_t>(a),
                              [](const WallContact& w, uint32_t k) { return w.particle < k; });
    const double alpha = mat_.damping;
    for (size_t k = a; k < b; ++k) {
      for (; c != wc.end() && c->particle == k; ++c) wall_update(*c);
      if (p_.flags[k] & fixed_motion) {
        p_.x[k] += p_.v[k] * dt_;
        continue;
      }
      p_.v[k] += damped(p_.f[k], p_.v[k], alpha) * (dt_ / p_.mass[k]);
      p_.w[k] += damped(p_.t[k], p_.w[k], alpha) * (dt_ / p_.inertia[k]);
      p_.x[k] += p_.v[k] * dt_;
    }
  }

  void finish() {
    for (Wall& w : m_.walls) {
      w.force.setZero();
      w.contact_stiffness = 0.0;
      w.contacts = 0;
    }
    // Sums in the fixed order of the contact list.
    for (const WallContact& c : in_.wall_contacts) {
      Wall& w = m_.walls[c.wall];
      w.force -= c.force;
      w.contact_stiffness += c.stiffness;
      w.contacts += c.stiffness > 0.0 ? 1 : 0;
    }
    update_servos(m_);
    for (Wall& w : m_.walls) w.point += w.velocity * dt_;

    // Cracks in bond order, so the record does not depend on which thread found them.
    std::vector<BrokenBond> all;
    for (auto& list : broken_) all.insert(all.end(), list.begin(), list.end());
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.bond < y.bond; });
    for (const BrokenBond& b : all) {
      const ParallelBond& bond = m_.bonds[b.bond];
      Crack crack;
      crack.position = b.point;
      crack.normal = b.normal;
      crack.time = m_.time + dt_;
      crack.step = m_.step + 1;
      crack.size = mat_.bond.radius_multiplier * std::min(p_.r[bond.i], p_.r[bond.j]);
      crack.id_i = p_.id[bond.i];
      crack.id_j = p_.id[bond.j];
      crack.mode = bond.broken;
      m_.cracks.push_back(crack);
    }
    m_.time += dt_;
    ++m_.step;
  }

  Model& m_;
  Particles& p_;
  Interactions& in_;
  const Material& mat_;
  const double dt_;
  std::vector<std::vector<BrokenBond>> broken_;
};

} // namespace

void step(Model& m) {
  update_neighbors(m);
  Stepper(m).run();
}

void cycle(Model& m, int64_t n) {
  for (int64_t s = 0; s < n; ++s) step(m);
}

} // namespace rj
