// Two-particle checks of the contact models against their formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model_fixtures.hpp"
#include "solve/cycle.hpp"
#include "solve/timestep.hpp"

using namespace rj;
using rj::test::two_spheres;

namespace {
constexpr double pi = std::numbers::pi;

// Both spheres follow prescribed motions, so the forces are those of the kinematics alone.
void prescribe(Model& m) {
  for (auto& f : m.particles.flags) f |= fixed_motion;
}
} // namespace

TEST(LinearContact, NormalForceIsStiffnessTimesOverlap) {
  const double r1 = 1e-3, r2 = 1.5e-3, overlap = 2e-6;
  Model m = two_spheres(r1, r2, r1 + r2 - overlap, test::stiff_rock());
  prescribe(m);
  m.dt = 1e-9;
  m.auto_timestep = false;
  step(m);
  const double kn = pi * r1 * r1 * m.material.contact.modulus / (r1 + r2);
  EXPECT_NEAR(m.particles.f[1].z(), kn * overlap, 1e-12 * kn * overlap);
  EXPECT_NEAR(m.particles.f[0].z(), -kn * overlap, 1e-12 * kn * overlap);
  EXPECT_DOUBLE_EQ(m.particles.f[1].x(), 0.0);
}

TEST(LinearContact, ShearGrowsWithStiffnessThenSlipsAtFriction) {
  const double r = 1e-3, overlap = 1e-6, speed = 1e-2, dt = 1e-7;
  Model m = two_spheres(r, r, 2 * r - overlap, test::stiff_rock());
  prescribe(m);
  m.particles.v[1] = Vec3(speed, 0, 0);
  m.auto_timestep = false;
  m.dt = dt;
  const double kn = pi * r * r * m.material.contact.modulus / (2 * r);
  const double ks = kn / m.material.contact.stiffness_ratio;
  const double mu = m.material.contact.friction;
  // Elastic stage: the sliding distance to slip is mu kn u / ks; stay well within it.
  const double slip_distance = mu * kn * overlap / ks;
  const int elastic_steps = static_cast<int>(0.5 * slip_distance / (speed * dt));
  cycle(m, elastic_steps - 1);
  const Vec3 n0 = (m.particles.x[1] - m.particles.x[0]).normalized();
  step(m);
  // Each force evaluation adds the increment of the velocity that moved the particles.
  const double ds = elastic_steps * speed * dt;
  const Vec3 f0 = m.particles.f[1];
  const Vec3 fs0 = f0 - f0.dot(n0) * n0;
  EXPECT_NEAR(fs0.norm(), ks * ds, 1e-6 * ks * ds);
  EXPECT_LT(fs0.x(), 0.0); // opposes the motion of j
  EXPECT_NEAR(f0.dot(n0), kn * overlap, 1e-4 * kn * overlap);
  // Slip stage: the shear force is capped at mu Fn.
  cycle(m, 2 * elastic_steps);
  const Vec3 n = (m.particles.x[1] - m.particles.x[0]).normalized();
  step(m);
  const Vec3 f = m.particles.f[1];
  const double fn = f.dot(n);
  const double fs = (f - fn * n).norm();
  EXPECT_NEAR(fs, mu * fn, 1e-9 * fn);
}

TEST(LinearContact, WallForceIsStiffnessTimesOverlap) {
  Material mat = test::stiff_rock();
  Model m;
  m.material = mat;
  const double r = 2e-3, overlap = 1e-6;
  m.particles.add(Vec3(0, 0, r - overlap), r, mat.density);
  m.particles.flags[0] |= fixed_motion;
  m.walls.push_back(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ()));
  m.walls[0].area = 1.0;
  m.auto_timestep = false;
  m.dt = 1e-9;
  step(m);
  const double kn = pi * r * r * mat.contact.modulus / r;
  EXPECT_NEAR(m.particles.f[0].z(), kn * overlap, 1e-12 * kn * overlap);
  EXPECT_NEAR(m.walls[0].normal_stress(), kn * overlap, 1e-12 * kn * overlap);
}

// A curved jaw (radius Rj about an axis along y through (0, 0, Rj)) pushes a ball touching
// it off its apex along the radius through the ball, by kn times the overlap.
// A finite wall is a plate with edges: a sphere beside it meets its rim, along the line from
// the rim's nearest point, and one that got behind it meets its back face; each with the force
// kn times the overlap. (Met only by its front face, a sphere sliding back over the face, or
// coming from behind, would start at the full depth its centre had reached past the plane.)
TEST(LinearContact, FiniteWallIsAPlateMetByItsRimAndBothFaces) {
  const Material mat = test::stiff_rock();
  const double r = 1e-3, overlap = 2e-6;
  const Wall plate = Wall::rectangle("plate", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 5e-3,
                                     5e-3); // 10 x 10 mm in z = 0, facing +z
  const double kn = pi * r * r * mat.contact.modulus / r;
  const Vec3 off_rim = Vec3(1, 0, 1).normalized(); // from the edge x = 5 mm, outwards and up
  const Vec3 rim_point(5e-3, 1e-3, 0.0);
  struct Case {
    Vec3 centre, normal;
  };
  for (const Case& c : {Case{Vec3(1e-3, 2e-3, r - overlap), Vec3::UnitZ()},
                        Case{Vec3(1e-3, 2e-3, -(r - overlap)), -Vec3::UnitZ()},
                        Case{rim_point + (r - overlap) * off_rim, off_rim}}) {
    const Wall::Touch t = plate.touch(c.centre);
    EXPECT_NEAR(t.distance, r - overlap, 1e-15);
    EXPECT_NEAR((t.normal - c.normal).norm(), 0.0, 1e-12);
    Model m;
    m.material = mat;
    m.particles.add(c.centre, r, mat.density);
    m.particles.flags[0] |= fixed_motion;
    m.walls.push_back(plate);
    m.auto_timestep = false;
    m.dt = 1e-9;
    step(m);
    const Vec3 f = m.particles.f[0];
    EXPECT_NEAR(f.dot(c.normal), kn * overlap, 1e-9 * kn * overlap);
    EXPECT_NEAR((f - f.dot(c.normal) * c.normal).norm(), 0.0, 1e-9 * kn * overlap);
  }
  // Farther than a radius from the rim, beside the plate: no force.
  Model m;
  m.material = mat;
  m.particles.add(rim_point + (r + 1e-6) * off_rim, r, mat.density);
  m.particles.flags[0] |= fixed_motion;
  m.walls.push_back(plate);
  m.auto_timestep = false;
  m.dt = 1e-9;
  step(m);
  EXPECT_EQ(m.particles.f[0], Vec3::Zero());
}

TEST(LinearContact, JawForceIsRadialStiffnessTimesOverlap) {
  Material mat = test::stiff_rock();
  const double r = 1e-3, overlap = 2e-6, jaw_radius = 15e-3, angle = 0.3;
  const Wall jaw = Wall::jaw("jaw", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitY(), jaw_radius, 0.5);
  const Vec3 axis(0, 0, jaw_radius);
  const Vec3 inward(-std::sin(angle), 0, std::cos(angle)); // from the surface to the axis
  const Vec3 centre = axis - (jaw_radius - r + overlap) * inward;
  EXPECT_NEAR(jaw.distance(centre), r - overlap, 1e-15);
  EXPECT_NEAR((jaw.normal_at(centre) - inward).norm(), 0.0, 1e-12);
  EXPECT_TRUE(jaw.covers(centre));
  // Beyond the arc (0.5 rad either side of the apex) the jaw is open.
  EXPECT_FALSE(jaw.covers(axis + jaw_radius * Vec3(std::sin(0.6), 0, -std::cos(0.6))));
  EXPECT_TRUE(jaw.covers(axis + jaw_radius * Vec3(std::sin(-0.45), 0, -std::cos(-0.45))));

  Model m;
  m.material = mat;
  m.particles.add(centre, r, mat.density);
  m.particles.flags[0] |= fixed_motion;
  m.walls.push_back(jaw);
  m.walls[0].area = 1.0;
  m.auto_timestep = false;
  m.dt = 1e-9;
  step(m);
  const double kn = pi * r * r * mat.contact.modulus / r;
  const Vec3 f = m.particles.f[0];
  EXPECT_NEAR(f.dot(inward), kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR((f - f.dot(inward) * inward).norm(), 0.0, 1e-9 * kn * overlap);
  // The jaw reports the force's component along its own normal (the loading direction).
  EXPECT_NEAR(m.walls[0].normal_stress(), kn * overlap * std::cos(angle), 1e-9 * kn * overlap);
}

namespace {

struct BondCase {
  Model m;
  BondSection section;
  double gap;
};

// Two bonded spheres of radius r with a small gap, so only the bond acts.
BondCase bonded_pair(double tensile, double shear) {
  const double r = 1e-3, gap = 1e-7;
  Material mat = test::stiff_rock();
  mat.bond.radius_multiplier = 0.8;
  BondCase c{two_spheres(r, r, 2 * r + gap, mat), BondSection(mat.bond, r, r), gap};
  test::add_bond(c.m, 0, 1, tensile, shear);
  prescribe(c.m);
  c.m.auto_timestep = false;
  c.m.dt = 1e-8;
  return c;
}

// Steps until the bond breaks (at most max_steps); returns the number of steps taken.
int run_until_broken(Model& m, int max_steps) {
  for (int s = 1; s <= max_steps; ++s) {
    step(m);
    if (!m.bonds[0].intact()) return s;
  }
  return -1;
}

} // namespace

TEST(ParallelBond, SectionFollowsPotyondyCundall) {
  ParallelBondProperties p;
  p.radius_multiplier = 0.5;
  p.modulus = 10e9;
  p.stiffness_ratio = 2.5;
  const BondSection s(p, 1e-3, 2e-3);
  const double rb = 0.5e-3;
  EXPECT_DOUBLE_EQ(s.radius, rb);
  EXPECT_DOUBLE_EQ(s.area, pi * rb * rb);
  EXPECT_DOUBLE_EQ(s.inertia, pi * std::pow(rb, 4) / 4);
  EXPECT_DOUBLE_EQ(s.polar, pi * std::pow(rb, 4) / 2);
  EXPECT_DOUBLE_EQ(s.kn, 10e9 / 3e-3);
  EXPECT_DOUBLE_EQ(s.ks, 10e9 / 3e-3 / 2.5);
}

TEST(ParallelBond, TensionForceThenTensileBreak) {
  const double speed = 1e-3;
  BondCase c = bonded_pair(1e300, 1e300);
  c.m.particles.v[1] = Vec3(0, 0, speed);
  const int steps = 50;
  cycle(c.m, steps);
  const double dn = steps * speed * c.m.dt;
  const double fn = c.section.kn * c.section.area * dn;
  EXPECT_NEAR(c.m.bonds[0].normal_force, fn, 1e-9 * fn);
  EXPECT_NEAR(c.m.particles.f[1].z(), -fn, 1e-9 * fn);
  EXPECT_NEAR(c.m.particles.f[0].z(), fn, 1e-9 * fn);

  // Breaks at the first evaluation whose edge stress reaches sigma_c.
  const double dd = speed * c.m.dt;
  const int expected = 120;
  BondCase b = bonded_pair(c.section.kn * (expected - 0.5) * dd, 1e300);
  b.m.particles.v[1] = Vec3(0, 0, speed);
  EXPECT_EQ(run_until_broken(b.m, 1000), expected);
  ASSERT_EQ(b.m.cracks.size(), 1u);
  const Crack& k = b.m.cracks[0];
  EXPECT_EQ(k.mode, CrackMode::tension);
  EXPECT_NEAR(k.position.z(), 1e-3 + 0.5 * (b.gap + (expected - 1) * dd), 1e-15);
  EXPECT_NEAR(k.normal.z(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(k.size, b.section.radius);
  EXPECT_EQ(b.m.particles.f[1].norm(), 0.0); // the broken bond carries nothing
}

TEST(ParallelBond, ShearForceThenShearBreak) {
  const double speed = 1e-3;
  BondCase c = bonded_pair(1e300, 1e300);
  c.m.particles.v[1] = Vec3(speed, 0, 0);
  const int steps = 50;
  cycle(c.m, steps);
  const double fs = c.section.ks * c.section.area * steps * speed * c.m.dt;
  EXPECT_NEAR(c.m.bonds[0].shear_force.norm(), fs, 1e-6 * fs);
  EXPECT_LT(c.m.bonds[0].shear_force.x(), 0.0);

  const double dd = speed * c.m.dt;
  const int expected = 80;
  BondCase b = bonded_pair(1e300, c.section.ks * (expected - 0.5) * dd);
  b.m.particles.v[1] = Vec3(speed, 0, 0);
  EXPECT_EQ(run_until_broken(b.m, 1000), expected);
  ASSERT_EQ(b.m.cracks.size(), 1u);
  EXPECT_EQ(b.m.cracks[0].mode, CrackMode::shear);
}

TEST(ParallelBond, TwistMomentThenShearBreak) {
  const double spin = 1.0;
  BondCase c = bonded_pair(1e300, 1e300);
  c.m.particles.w[1] = Vec3(0, 0, spin);
  const int steps = 40;
  cycle(c.m, steps);
  const double mt = c.section.ks * c.section.polar * steps * spin * c.m.dt;
  EXPECT_NEAR(c.m.bonds[0].twist_moment, -mt, 1e-9 * mt);
  EXPECT_NEAR(c.m.particles.t[1].z(), -mt, 1e-9 * mt);
  EXPECT_NEAR(c.m.bonds[0].shear_force.norm(), 0.0, 1e-12);

  // tau = |Mt| Rb / Jb = ksb Rb theta.
  const double dtheta = spin * c.m.dt;
  const int expected = 150;
  BondCase b = bonded_pair(1e300, c.section.ks * c.section.radius * (expected - 0.5) * dtheta);
  b.m.particles.w[1] = Vec3(0, 0, spin);
  EXPECT_EQ(run_until_broken(b.m, 1000), expected);
  ASSERT_EQ(b.m.cracks.size(), 1u);
  EXPECT_EQ(b.m.cracks[0].mode, CrackMode::shear);
}

TEST(ParallelBond, BendingMomentThenTensileBreak) {
  const double spin = 1.0;
  BondCase c = bonded_pair(1e300, 1e300);
  // Opposite spins about x: relative rotation without relative motion at the contact point.
  c.m.particles.w[0] = Vec3(-spin, 0, 0);
  c.m.particles.w[1] = Vec3(spin, 0, 0);
  const int steps = 40;
  cycle(c.m, steps);
  const double mb = c.section.kn * c.section.inertia * steps * 2 * spin * c.m.dt;
  EXPECT_NEAR(c.m.bonds[0].bending_moment.x(), -mb, 1e-9 * mb);
  EXPECT_NEAR(c.m.particles.t[1].x(), -mb, 1e-9 * mb);
  EXPECT_NEAR(c.m.particles.t[0].x(), mb, 1e-9 * mb);
  EXPECT_NEAR(c.m.bonds[0].shear_force.norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.m.bonds[0].normal_force, 0.0, 1e-12);

  // sigma = |Mb| Rb / Ib = knb Rb theta.
  const double dtheta = 2 * spin * c.m.dt;
  const int expected = 90;
  BondCase b = bonded_pair(c.section.kn * c.section.radius * (expected - 0.5) * dtheta, 1e300);
  b.m.particles.w[0] = Vec3(-spin, 0, 0);
  b.m.particles.w[1] = Vec3(spin, 0, 0);
  EXPECT_EQ(run_until_broken(b.m, 1000), expected);
  ASSERT_EQ(b.m.cracks.size(), 1u);
  EXPECT_EQ(b.m.cracks[0].mode, CrackMode::tension);
}

TEST(ParallelBond, CoulombShearStrengthFallsWithTension) {
  ParallelBondProperties p;
  p.coulomb = true;
  p.friction_angle = 30.0 * pi / 180.0;
  const BondSection s(p, 1e-3, 1e-3);
  ParallelBond b;
  b.tensile_strength = 1e300;
  b.shear_strength = 10e6;                                      // cohesion
  b.normal_force = 2e6 * s.area;                                // 2 MPa tension
  const double limit = 10e6 - 2e6 * std::tan(p.friction_angle); // tau_c = c - sigma tan(phi)
  b.shear_force = Vec3(0.999 * limit * s.area, 0, 0);
  EXPECT_EQ(b.failure(p, s), CrackMode::none);
  b.shear_force = Vec3(1.001 * limit * s.area, 0, 0);
  EXPECT_EQ(b.failure(p, s), CrackMode::shear);
  // Compression raises the limit: the same shear force holds under 2 MPa of compression.
  b.normal_force = -2e6 * s.area;
  EXPECT_EQ(b.failure(p, s), CrackMode::none);
  // Twist adds |Mt| R / J to the shear stress.
  b.shear_force.setZero();
  b.twist_moment = 1.001 * (10e6 + 2e6 * std::tan(p.friction_angle)) * s.polar / s.radius;
  EXPECT_EQ(b.failure(p, s), CrackMode::shear);
}
