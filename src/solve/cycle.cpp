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
    // Gain from the stiffness of the wall's contacts: a stress error e closes in about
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

} // namespace

void step(Model& m) {
  update_neighbors(m);
  Particles& p = m.particles;
  Interactions& in = m.interactions;
  const double dt = m.dt;
  const Material& mat = m.material;
  const double alpha = mat.damping;
  const size_t n = p.size();
  const bool has_gravity = !m.gravity.isZero(0.0);
  const double gravity_mass_factor = mat.density * 4.0 / 3.0 * std::numbers::pi;
  const int colors = static_cast<int>(in.color_begin.size()) - 1;
  const int ranks = static_cast<int>(in.wall_rank_begin.size()) - 1;

  const int threads = omp_get_max_threads();
  std::vector<std::vector<BrokenBond>> broken(threads);

  // Small models run on one thread: a barrier costs more than their whole step.
  const bool parallel = n + in.pairs.size() > 4096;
#pragma omp parallel if (parallel)
  {
    const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
    for (size_t k = 0; k < n; ++k) {
      p.f[k] = has_gravity ? Vec3(gravity_mass_factor * p.r[k] * p.r[k] * p.r[k] * m.gravity)
                           : Vec3::Zero();
      p.t[k].setZero();
    }
#pragma omp single
    for (const AppliedLoad& l : m.loads) {
      p.f[l.particle] += l.force;
      p.t[l.particle] += l.moment;
    }

    for (int c = 0; c < colors; ++c) {
      const uint32_t begin = in.color_begin[c], end = in.color_begin[c + 1];
      if (begin == end) continue;
      // The last colour holds pairs that did not fit in the others and may share particles.
      const bool serial = c == 63;
#pragma omp for schedule(static)
      for (uint32_t q = begin; q < end; ++q) {
        if (serial && tid != 0) continue;
        const Pair& pair = in.pairs[q];
        const uint32_t i = pair.i, j = pair.j;
        const ContactKinematics k =
            sphere_kinematics(p.x[i], p.r[i], p.v[i], p.w[i], p.x[j], p.r[j], p.v[j], p.w[j], dt);
        const double kn = mat.contact.normal_stiffness(p.r[i], p.r[j]);
        Vec3 force = in.contacts[q].update(k, kn, kn / mat.contact.stiffness_ratio,
                                           mat.contact.friction, dt);
        Vec3 moment = Vec3::Zero();
        if (pair.bond >= 0) {
          ParallelBond& bond = m.bonds[pair.bond];
          if (bond.intact()) {
            const BondSection section(mat.bond, p.r[i], p.r[j]);
            const ParallelBond::Load load = bond.update(k, section, mat.bond, dt);
            force += load.force;
            moment = load.moment;
            if (!bond.intact())
              broken[tid].push_back({static_cast<uint32_t>(pair.bond), k.point, k.normal});
          }
        }
        p.f[j] += force;
        p.f[i] -= force;
        p.t[j] += k.arm_j.cross(force) + moment;
        p.t[i] -= k.arm_i.cross(force) + moment;
      }
    }

    for (int r = 0; r < ranks; ++r) {
#pragma omp for schedule(static)
      for (uint32_t q = in.wall_rank_begin[r]; q < in.wall_rank_begin[r + 1]; ++q) {
        WallContact& c = in.wall_contacts[q];
        const Wall& wall = m.walls[c.wall];
        const uint32_t k = c.particle;
        ContactKinematics kin;
        kin.normal = wall.normal; // from the wall (body i) to the particle (body j)
        kin.normal_old = wall.normal;
        const double d = wall.distance(p.x[k]);
        kin.gap = d - p.r[k];
        kin.arm_j = -p.r[k] * wall.normal;
        kin.arm_i = Vec3::Zero();
        kin.point = p.x[k] + kin.arm_j;
        kin.velocity = p.v[k] + p.w[k].cross(kin.arm_j) - wall.velocity;
        kin.spin = p.w[k];
        kin.mean_spin_normal = 0.5 * p.w[k].dot(wall.normal);
        const bool touching = kin.gap < 0.0 && d > -p.r[k] && wall.covers(p.x[k]);
        if (!touching) kin.gap = 1.0; // out of the rectangle or behind: no contact
        const double kn = mat.contact.wall_normal_stiffness(p.r[k]);
        c.force = c.contact.update(kin, kn, kn / mat.contact.stiffness_ratio, wall.friction, dt);
        c.stiffness = touching ? kn : 0.0;
        p.f[k] += c.force;
        p.t[k] += kin.arm_j.cross(c.force);
      }
    }

#pragma omp single
    {
      for (Wall& w : m.walls) {
        w.force.setZero();
        w.contact_stiffness = 0.0;
        w.contacts = 0;
      }
      // Sums in the fixed order of the contact list.
      for (const WallContact& c : in.wall_contacts) {
        Wall& w = m.walls[c.wall];
        w.force -= c.force;
        w.contact_stiffness += c.stiffness;
        w.contacts += c.stiffness > 0.0 ? 1 : 0;
      }
      update_servos(m);
    }

#pragma omp for schedule(static)
    for (size_t k = 0; k < n; ++k) {
      if (p.flags[k] & fixed_motion) {
        p.x[k] += p.v[k] * dt;
        continue;
      }
      p.v[k] += damped(p.f[k], p.v[k], alpha) * (dt / p.mass[k]);
      p.w[k] += damped(p.t[k], p.w[k], alpha) * (dt / p.inertia[k]);
      p.x[k] += p.v[k] * dt;
    }
  }

  for (Wall& w : m.walls) w.point += w.velocity * dt;

  // Cracks in bond order, so the record does not depend on which thread found them.
  std::vector<BrokenBond> all;
  for (auto& list : broken) all.insert(all.end(), list.begin(), list.end());
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.bond < b.bond; });
  for (const BrokenBond& b : all) {
    const ParallelBond& bond = m.bonds[b.bond];
    Crack c;
    c.position = b.point;
    c.normal = b.normal;
    c.time = m.time + dt;
    c.step = m.step + 1;
    c.size = mat.bond.radius_multiplier * std::min(p.r[bond.i], p.r[bond.j]);
    c.id_i = p.id[bond.i];
    c.id_j = p.id[bond.j];
    c.mode = bond.broken;
    c.on_joint = false;
    m.cracks.push_back(c);
  }

  m.time += dt;
  ++m.step;
}

void cycle(Model& m, int64_t n) {
  for (int64_t s = 0; s < n; ++s) step(m);
}

} // namespace rj
