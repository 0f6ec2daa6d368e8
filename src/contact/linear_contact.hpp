#pragma once
// Linear contact with Coulomb friction (ball-ball and ball-wall):
//   Fn = kn u (u the overlap), Fs <- Fs - ks dus, |Fs| <= mu Fn,
//   kn = A E*/L with A = pi min(R1,R2)^2, L = R1 + R2 (wall: L = R), ks = kn/kappa*.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "contact/energy.hpp"
#include "contact/kinematics.hpp"

namespace rj {

struct LinearContactProperties {
  double modulus = 0.0;         // E* (Pa)
  double stiffness_ratio = 1.0; // kappa* = kn/ks
  double friction = 0.0;        // mu = tan(phi_p)

  double normal_stiffness(double ri, double rj) const {
    return normal_stiffness_from(std::min(ri, rj), 1.0 / (ri + rj));
  }
  // The same from min(R1,R2) and 1/(R1+R2), when the caller has them already.
  double normal_stiffness_from(double rmin, double inv_rsum) const {
    return std::numbers::pi * rmin * rmin * modulus * inv_rsum;
  }
  double wall_normal_stiffness(double r) const { return std::numbers::pi * r * modulus; }
};

struct LinearContact {
  Vec3 shear_force = Vec3::Zero(); // on body j, in the contact plane (N)

  // Advances the contact by one step and returns the force on body j (body i gets its
  // opposite). A contact that does not overlap carries nothing and forgets its history.
  // With e, adds what the step did to the energy.
  // Inlined, so that the solver's untracked step (e a null constant) carries no energy code.
  [[gnu::always_inline]] Vec3 update(const ContactKinematics& k, double kn, double ks,
                                     double friction, double dt, ContactEnergy* e = nullptr) {
    const double overlap = k.overlap();
    if (overlap <= 0.0) {
      shear_force.setZero();
      return Vec3::Zero();
    }
    const double fn = kn * overlap;
    shear_force = k.rotate_with_plane(shear_force) - ks * k.shear_increment(dt);
    const double limit = friction * fn;
    const double fs2 = shear_force.squaredNorm();
    if (limit <= 0.0) {
      shear_force.setZero(); // frictionless (the paper's calibration): nothing to scale
    } else if (fs2 > limit * limit) {
      if (e) e->slip += limit * (std::sqrt(fs2) - limit) / ks;
      shear_force *= limit / std::sqrt(fs2);
    }
    if (e) e->strain += 0.5 * kn * overlap * overlap + spring_energy(shear_force.squaredNorm(), ks);
    return fn * k.normal + shear_force;
  }
};

} // namespace rj
