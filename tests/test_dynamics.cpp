// Motion of small models against closed forms: free fall, energy conservation, a bonded
// cantilever against Euler-Bernoulli, and the critical time step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model_fixtures.hpp"
#include "solve/cycle.hpp"
#include "solve/timestep.hpp"

using namespace rj;

namespace {
constexpr double pi = std::numbers::pi;

double kinetic(const Particles& p, const std::vector<Vec3>& v_before) {
  double e = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    // Velocities live at half steps: the mean of the two around a position is its velocity.
    const Vec3 v = 0.5 * (v_before[k] + p.v[k]);
    e += 0.5 * p.mass[k] * v.squaredNorm();
  }
  return e;
}
} // namespace

TEST(Dynamics, FreeFallFollowsTheAnalyticTrajectory) {
  Model m;
  m.material = test::stiff_rock();
  m.particles.add(Vec3(0, 0, 10), 1e-3, m.material.density);
  m.gravity = Vec3(0, 0, -9.81);
  m.auto_timestep = false;
  m.dt = 1e-4;
  const int n = 5000;
  cycle(m, n);
  const double t = n * m.dt;
  // Velocity starts at the half step -dt/2 at rest, so the leapfrog path is the parabola of
  // an initial speed g dt/2: z = z0 - g t (t + dt)/2, converging to g t^2/2 as dt -> 0.
  EXPECT_NEAR(m.particles.x[0].z(), 10 - 0.5 * 9.81 * t * (t + m.dt), 1e-9);
  EXPECT_NEAR(m.particles.v[0].z(), -9.81 * t, 1e-9);
  EXPECT_NEAR(m.particles.x[0].z(), 10 - 0.5 * 9.81 * t * t, 9.81 * t * m.dt);
  EXPECT_NEAR(m.time, t, 1e-12);
}

TEST(Dynamics, ElasticCollisionKeepsEnergy) {
  const double r = 1e-3;
  Model m = test::two_spheres(r, r, 2 * r + 2e-6, test::stiff_rock());
  m.material.contact.friction = 0;
  m.particles.v[1] = Vec3(0, 0, -0.1);
  m.particles.v[0] = Vec3(0, 0, 0.1);
  rebuild_neighbors(m, false);
  m.auto_timestep = false;
  m.dt = 1e-3 * m.critical_dt;
  const double kn = m.material.contact.normal_stiffness(r, r);
  double e0 = -1, worst = 0;
  bool touched = false;
  for (int s = 0; s < 10000; ++s) {
    const std::vector<Vec3> v_before = m.particles.v;
    const Vec3 d = m.particles.x[1] - m.particles.x[0];
    const double overlap = std::max(0.0, 2 * r - d.norm());
    touched = touched || overlap > 0;
    step(m);
    const double e = kinetic(m.particles, v_before) + 0.5 * kn * overlap * overlap;
    if (e0 < 0) e0 = e;
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  EXPECT_TRUE(touched);
  EXPECT_GT(m.particles.v[1].z(), 0.0); // bounced back
  RecordProperty("worst_relative_energy_error", std::to_string(worst));
  EXPECT_LT(worst, 1e-6);
}

TEST(Dynamics, UndampedBondedOscillationKeepsEnergy) {
  const double r = 1e-3;
  Model m = test::two_spheres(r, r, 2 * r + 1e-6, test::stiff_rock());
  test::add_bond(m, 0, 1, 1e300, 1e300);
  m.particles.v[1] = Vec3(0, 0, 1e-3); // amplitude well inside the gap: no contact force
  rebuild_neighbors(m, false);
  m.auto_timestep = false;
  m.dt = 1e-3 * m.critical_dt;
  const BondSection s(m.material.bond, r, r);
  const double k = s.kn * s.area;
  double e0 = -1, worst = 0, fmax = 0;
  for (int n = 0; n < 10000; ++n) {
    const std::vector<Vec3> v_before = m.particles.v;
    step(m);
    const double fn = m.bonds[0].normal_force;
    fmax = std::max(fmax, std::abs(fn));
    const double e = kinetic(m.particles, v_before) + fn * fn / (2 * k);
    if (e0 < 0) e0 = e;
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  // The pair oscillated through several periods: omega = sqrt(2k/m).
  const double omega = std::sqrt(2 * k / m.particles.mass[0]);
  EXPECT_GT(10000 * m.dt * omega / (2 * pi), 1.0);
  EXPECT_NEAR(fmax, k * 1e-3 / omega, 1e-3 * k * 1e-3 / omega);
  RecordProperty("worst_relative_energy_error", std::to_string(worst));
  EXPECT_LT(worst, 1e-6);
}

TEST(Dynamics, BondedCantileverDeflectsAsEulerBernoulli) {
  const double r = 1e-3, load = 1e-3;
  const int bonds = 10;
  Material mat = test::stiff_rock();
  mat.damping = 0.7;
  Model m;
  m.material = mat;
  m.reorder = false;
  for (int k = 0; k <= bonds; ++k) m.particles.add(Vec3(k * (2 * r + 1e-9), 0, 0), r, mat.density);
  for (int k = 0; k < bonds; ++k) test::add_bond(m, k, k + 1, 1e300, 1e300);
  m.particles.flags[0] |= fixed_motion;
  m.loads.push_back({static_cast<uint32_t>(bonds), Vec3(0, 0, -load), Vec3::Zero()});
  double previous = 0;
  for (int block = 0; block < 400; ++block) {
    cycle(m, 1000);
    const double z = m.particles.x[bonds].z();
    if (block > 20 && std::abs(z - previous) < 1e-9 * std::abs(z)) break;
    previous = z;
  }
  const BondSection s(mat.bond, r, r);
  const double length = m.particles.x0[bonds].x() - m.particles.x0[0].x();
  const double youngs = mat.bond.modulus;
  const double expected = load * std::pow(length, 3) / (3 * youngs * s.inertia);
  const double deflection = -m.particles.x[bonds].z();
  RecordProperty("deflection_over_euler_bernoulli", std::to_string(deflection / expected));
  EXPECT_NEAR(deflection, expected, 0.05 * expected);
}

TEST(TimeStep, AboveCriticalIsRefused) {
  const double r = 1e-3;
  Model m = test::two_spheres(r, r, 2 * r, test::stiff_rock());
  test::add_bond(m, 0, 1, 1e300, 1e300);
  rebuild_neighbors(m, false);
  const double crit = critical_timestep(m);
  EXPECT_GT(crit, 0.0);
  try {
    set_timestep(m, 1.01 * crit);
    FAIL() << "a time step above the critical one was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the critical time step"), std::string::npos);
  }
  EXPECT_NO_THROW(set_timestep(m, crit));
}
