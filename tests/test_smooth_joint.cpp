// The smooth-joint contact model against its formulas, in the engine across a tilted joint,
// and joint insertion into a bonded lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "joint/joint_surface.hpp"
#include "model_fixtures.hpp"
#include "procedure/bonding.hpp"
#include "procedure/insert_joint.hpp"
#include "solve/cycle.hpp"
#include "state/model_state.hpp"
#include "surface/synthetic.hpp"

namespace rj {
namespace {

SmoothJointProperties joint_props() {
  SmoothJointProperties p;
  p.normal_stiffness = 4e13;
  p.shear_stiffness = 1e13;
  p.friction = 0.6;
  p.dilation_angle = 0.0;
  return p;
}

constexpr double area = 2e-7; // m2

TEST(SmoothJoint, NormalForceIsStiffnessTimesAreaTimesOverlapAlongTheJointNormal) {
  SmoothJoint sj;
  sj.normal = Vec3(std::sin(0.3), 0.0, std::cos(0.3));
  const Vec3 f = sj.update(1e-7, Vec3::Zero(), area, joint_props());
  EXPECT_NEAR(sj.normal_force, 4e13 * area * 1e-7, 1e-12);
  EXPECT_NEAR((f - sj.normal_force * sj.normal).norm(), 0.0, 1e-12);
  EXPECT_EQ(sj.state, JointState::sticking);
}

TEST(SmoothJoint, ShearGrowsWithStiffnessThenSlipsAtFriction) {
  const SmoothJointProperties p = joint_props();
  SmoothJoint sj;
  const double overlap = 1e-7, fn = p.normal_stiffness * area * overlap;
  const Vec3 step(1e-9, 0.0, 0.0);
  sj.update(overlap, step, area, p);
  EXPECT_NEAR(sj.shear_force.x(), -p.shear_stiffness * area * 1e-9, 1e-15);
  EXPECT_EQ(sj.state, JointState::sticking);
  for (int k = 0; k < 300; ++k) sj.update(overlap, step, area, p); // 240 reach the limit
  EXPECT_NEAR(sj.shear_force.norm(), p.friction * fn, 1e-12);
  EXPECT_LT(sj.shear_force.x(), 0.0); // against the motion of j
  EXPECT_EQ(sj.state, JointState::sliding);
  EXPECT_NEAR(sj.normal_force, fn, 1e-12); // no dilation with psi = 0
}

TEST(SmoothJoint, DilationAddsToTheOverlapWhileUnbondedAndTurnsWithNoShearLost) {
  SmoothJointProperties p = joint_props();
  SmoothJoint sj;
  const double overlap = 1e-7, kn = p.normal_stiffness * area;
  sj.dilation = 2e-8; // set by the engine from the walls' slide
  sj.update(overlap, Vec3(1e-9, 0, 0), area, p);
  EXPECT_NEAR(sj.normal_force, kn * (overlap + 2e-8), 1e-9);
  // The plane turns 10 degrees about y: the shear force stays in it, as large as before.
  const double fs = sj.shear_force.norm();
  const Vec3 n(std::sin(0.1745), 0.0, std::cos(0.1745));
  sj.turn_to(n);
  EXPECT_NEAR(sj.shear_force.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(sj.shear_force.norm(), fs, 1e-12 * fs);
  EXPECT_EQ(sj.normal, n);
}

TEST(SmoothJoint, OpensWithoutForceAndForgetsItsShearWhenPulledApart) {
  SmoothJoint sj;
  const SmoothJointProperties p = joint_props();
  sj.update(1e-7, Vec3(1e-9, 0, 0), area, p);
  ASSERT_GT(sj.shear_force.norm(), 0.0);
  const Vec3 f = sj.update(-1e-9, Vec3::Zero(), area, p);
  EXPECT_EQ(f.norm(), 0.0);
  EXPECT_EQ(sj.shear_force.norm(), 0.0);
  EXPECT_EQ(sj.state, JointState::open);
}

TEST(SmoothJoint, BondedCarriesTensionUntilItsStrengthThenBreaksInTension) {
  SmoothJointProperties p = joint_props();
  SmoothJoint sj;
  sj.bonded = true;
  sj.tensile_strength = 2e6;
  sj.shear_strength = 1e7;
  const double kn = p.normal_stiffness * area;
  const double at_strength = 2e6 * area / kn; // opening that reaches sigma_c
  sj.update(-0.99 * at_strength, Vec3::Zero(), area, p);
  EXPECT_EQ(sj.state, JointState::bonded);
  EXPECT_NEAR(sj.normal_force, -0.99 * 2e6 * area, 1e-9);
  const Vec3 f = sj.update(-1.01 * at_strength, Vec3::Zero(), area, p);
  EXPECT_FALSE(sj.bonded);
  EXPECT_EQ(sj.broken, CrackMode::tension);
  EXPECT_EQ(sj.state, JointState::open);
  EXPECT_EQ(f.norm(), 0.0);
}

TEST(SmoothJoint, BondedBreaksInShearAtCohesionPlusFrictionTimesNormalStress) {
  SmoothJointProperties p = joint_props();
  SmoothJoint sj;
  sj.bonded = true;
  sj.tensile_strength = 1e7;
  sj.shear_strength = 3e6;
  const double overlap = 1e-7, kn = p.normal_stiffness * area, ks = p.shear_stiffness * area;
  const double fn = kn * overlap;
  const double strength = 3e6 * area + p.friction * fn; // N
  const double s = 1e-10;
  int steps = 0;
  while (sj.bonded && steps < 100000) {
    sj.update(overlap, Vec3(s, 0, 0), area, p);
    ++steps;
  }
  ASSERT_FALSE(sj.bonded);
  EXPECT_EQ(sj.broken, CrackMode::shear);
  // It broke on the first step whose shear force reached the strength ...
  EXPECT_NEAR(steps, std::ceil(strength / (ks * s)), 1.0);
  // ... and then obeys the unbonded friction limit.
  EXPECT_NEAR(sj.shear_force.norm(), p.friction * fn, 1e-9);
  EXPECT_EQ(sj.state, JointState::sliding);
}

// Two spheres across a planar joint that closes by 0.1 um: the joint acts while the spheres
// are within the walls' reach (one smaller radius beyond touching), its area growing from zero
// over the first tenth of that radius inside the reach; beyond the reach no force.
TEST(SmoothJoint, InTheEngineTheAreaGrowsOverATenthOfTheRadiusInsideTheWallsReach) {
  Material mat = test::stiff_rock();
  mat.smooth_joint = joint_props();
  const double r = 5e-4, reach = 2 * r + SmoothJoint::wall_reach * r;
  for (double inside : {-0.02, 0.02, 0.05, 0.2, 1.1}) { // how far within the reach, in radii
    const double distance = reach - inside * r;
    Model m = test::two_spheres(r, r, distance, mat);
    SyntheticSpec plane;
    plane.kind = SyntheticKind::planar;
    plane.length = plane.width = 0.01;
    plane.resolution = 1e-3;
    TriangleMesh s = make_synthetic_surface(plane);
    for (Vec3& v : s.vertices) v.z() = 0.5 * distance;
    m.joint = std::make_shared<const JointSurface>(s);
    m.particles.side = {-1, 1};
    m.particles.joint_distance = {m.joint->distance(m.particles.x[0]),
                                  m.joint->distance(m.particles.x[1])};
    m.auto_timestep = false;
    m.dt = 1e-9;
    m.particles.x[1].z() -= 1e-7; // closes the joint by 0.1 um
    step(m);
    const double full = mat.smooth_joint.normal_stiffness * std::numbers::pi * r * r * 1e-7;
    const double ramp = std::clamp((inside * r + 1e-7) / (0.1 * r), 0.0, 1.0);
    const double fn = m.smooth_joints.empty() ? 0.0 : m.smooth_joints.at(0).normal_force;
    EXPECT_NEAR(fn, ramp * full, 1e-9 * full) << inside;
  }
}

// Two spheres across a planar joint tilted 30 degrees about y: the centre line is vertical,
// the joint normal is not. The force follows the joint, and no moment acts.
TEST(SmoothJoint, InTheEngineTheForceFollowsTheJointNormalNotTheCentreLine) {
  Material mat = test::stiff_rock();
  mat.smooth_joint = joint_props();
  mat.damping = 0.0;
  const double r = 5e-4;
  // Overlapping by more than the area's ramp (a tenth of R), so the full area acts.
  Model m = test::two_spheres(r, r, 2 * r - 0.15 * r, mat);
  const double tilt = 30.0 * std::numbers::pi / 180.0;
  TriangleMesh plane;
  // A plane through the contact point, normal (sin t, 0, cos t).
  const Vec3 n(std::sin(tilt), 0.0, std::cos(tilt)), c(0, 0, 0.925 * r);
  const Vec3 u = Vec3::UnitY().cross(n).normalized(), v = n.cross(u);
  for (int a = -1; a <= 1; a += 2)
    for (int b = -1; b <= 1; b += 2) plane.vertices.push_back(c + 0.01 * (a * u + b * v));
  plane.triangles = {{0, 2, 3}, {0, 3, 1}};
  m.joint = std::make_shared<const JointSurface>(plane);
  m.particles.side = {-1, 1};
  const double d0 = m.joint->distance(m.particles.x[0]), d1 = m.joint->distance(m.particles.x[1]);
  m.particles.joint_distance = {d0, d1};
  m.auto_timestep = false;
  m.dt = 1e-9;
  // Push the upper sphere down by 1e-7 m relative to where the joint was inserted.
  m.particles.x[1].z() -= 1e-7;
  step(m);
  ASSERT_EQ(m.smooth_joints.size(), 1u);
  const SmoothJoint& sj = m.smooth_joints[0];
  EXPECT_NEAR((sj.normal - n).norm(), 0.0, 1e-12);
  const double overlap = 1e-7 * std::cos(tilt);
  const double rb = mat.bond.radius_multiplier * r;
  const double expected = mat.smooth_joint.normal_stiffness * std::numbers::pi * rb * rb * overlap;
  EXPECT_NEAR(sj.normal_force, expected, 1e-9 * expected);
  // The force on the upper particle is along +n; the motion follows it (no moment, no spin).
  const Vec3 dir = m.particles.v[1].normalized();
  EXPECT_NEAR((dir - n).norm(), 0.0, 1e-9);
  EXPECT_EQ(m.particles.w[0].norm(), 0.0);
  EXPECT_EQ(m.particles.w[1].norm(), 0.0);
}

// A planar joint tilted 30 degrees about y through (0, 0, h), as one two-triangle surface.
std::shared_ptr<const JointSurface> tilted_plane(double h) {
  const double tilt = 30.0 * std::numbers::pi / 180.0;
  const Vec3 n(std::sin(tilt), 0.0, std::cos(tilt)), c(0, 0, h);
  const Vec3 u = Vec3::UnitY().cross(n).normalized(), v = n.cross(u);
  TriangleMesh plane;
  for (int a = -1; a <= 1; a += 2)
    for (int b = -1; b <= 1; b += 2) plane.vertices.push_back(c + 0.01 * (a * u + b * v));
  plane.triangles = {{0, 2, 3}, {0, 3, 1}};
  return std::make_shared<const JointSurface>(plane);
}

// A grain below the joint loses its only bond: it becomes gouge. The smooth joint it has with
// the grain above acts on while they touch; once they have parted, they meet again by an
// ordinary contact along the centre line, not along the (tilted) joint plane.
TEST(Gouge, AGrainThatLosesItsLastBondMeetsTheOtherSideByOrdinaryContacts) {
  Material mat = test::stiff_rock();
  mat.smooth_joint = joint_props();
  mat.damping = 0.0;
  const double r = 5e-4;
  Model m = test::two_spheres(r, r, 2 * r - 0.15 * r, mat); // 0 below, 1 above
  m.particles.add(Vec3(0, 0, -2 * r), r, mat.density);      // 2 below, bonded to 0
  m.particles.v[2] = Vec3(0, 0, -1.0);                      // pulling its bond apart
  test::add_bond(m, 0, 2, 1.0, 1e12);                       // 1 Pa in tension: it breaks
  m.joint = tilted_plane(0.925 * r);
  m.particles.side = {-1, 1, -1};
  m.particles.joint_distance = {m.joint->distance(m.particles.x[0]),
                                m.joint->distance(m.particles.x[1]),
                                m.joint->distance(m.particles.x[2])};
  m.auto_timestep = false;
  m.dt = 1e-9;
  for (int k = 0; k < 20 && (m.bonds.empty() || m.bonds[0].intact()); ++k) step(m);
  ASSERT_FALSE(m.bonds[0].intact());
  EXPECT_TRUE(m.particles.flags[0] & gouge);
  EXPECT_TRUE(m.particles.flags[2] & gouge); // its only bond was that one too
  EXPECT_FALSE(m.particles.flags[1] & gouge);
  step(m);
  ASSERT_EQ(m.smooth_joints.size(), 1u); // the joint acts on while they touch
  // Parted beyond the neighbour lists' reach, then brought back to touch.
  m.particles.v[1].setZero();
  m.particles.x[1] = m.particles.x[0] + Vec3(0, 0, 4 * r);
  invalidate_neighbors(m);
  step(m);
  EXPECT_TRUE(m.smooth_joints.empty());
  m.particles.v[0].setZero();
  m.particles.v[1].setZero();
  m.particles.x[1] = m.particles.x[0] + Vec3(0.3 * r, 0, 1.8 * r);
  invalidate_neighbors(m);
  const Vec3 d = m.particles.x[1] - m.particles.x[0]; // where the next step's forces act
  step(m);
  EXPECT_TRUE(m.smooth_joints.empty());
  // The force on the upper grain is the linear contact's, kn times the overlap, along the
  // centre line.
  const double overlap = 2 * r - d.norm();
  const double kn = mat.contact.normal_stiffness_from(r, 1.0 / (2 * r));
  const Vec3 f = m.particles.f[1];
  EXPECT_NEAR(f.dot(d.normalized()), kn * overlap, 1e-6 * kn * overlap);
  EXPECT_NEAR((f - f.dot(d.normalized()) * d.normalized()).norm(), 0.0, 1e-9 * f.norm());
}

// In a jointed specimen a bond cluster is damped in its own frame: a bonded pair that
// vibrates along its bond while it drifts that way keeps its drift (its momentum) exactly and
// loses its vibration. Damped in the absolute frame, as without a joint, both grains are
// damped against the drift, which the bond's fluctuating force drags down.
TEST(ClusterFrames, ABondedPairKeepsItsDriftAndLosesItsVibration) {
  Material mat = test::stiff_rock();
  mat.damping = 0.7;
  const double r = 5e-4;
  auto run = [&](bool jointed, double& drift, double& vibration) {
    Model m;
    m.material = mat;
    m.reorder = false;
    m.particles.add(Vec3::Zero(), r, mat.density);
    m.particles.add(Vec3(2 * r, 0, 0), r, mat.density);
    test::add_bond(m, 0, 1, 1e12, 1e12);
    if (jointed) {
      m.joint = tilted_plane(0.05); // far above: both grains on one side
      m.particles.side = {-1, -1};
      m.particles.joint_distance = {0.05, 0.05};
    }
    m.particles.v[0] = Vec3(0.99, 0, 0);
    m.particles.v[1] = Vec3(1.01, 0, 0);
    for (int k = 0; k < 3000; ++k) step(m);
    drift = 0.5 * (m.particles.v[0] + m.particles.v[1]).x();
    vibration = std::abs((m.particles.v[1] - m.particles.v[0]).x());
  };
  double drift = 0, vibration = 0, drift_abs = 0, vibration_abs = 0;
  run(true, drift, vibration);
  run(false, drift_abs, vibration_abs);
  EXPECT_NEAR(drift, 1.0, 1e-12);
  EXPECT_LT(vibration, 1e-3 * 0.02);
  EXPECT_LT(drift_abs, 0.99);
}

// A bonded cubic lattice with a saw-tooth joint across it.
Model jointed_lattice(int nx, int ny, int nz, double r) {
  Material mat = test::stiff_rock();
  mat.smooth_joint = joint_props();
  return test::bonded_lattice(nx, ny, nz, r, mat);
}

TEST(JointInsertion, SidesFollowTheSurfaceAndEveryPairAcrossBecomesASmoothJoint) {
  const double r = 5e-4;
  Model m = jointed_lattice(12, 4, 8, r);
  const size_t bonds_before = m.bonds.size();
  SyntheticSpec saw;
  saw.kind = SyntheticKind::sawtooth;
  saw.length = 0.016;
  saw.width = 0.006;
  saw.resolution = 5e-4;
  saw.wavelength = 0.004;
  saw.angle = 20.0 * std::numbers::pi / 180.0;
  const TriangleMesh surface = make_synthetic_surface(saw);
  const JointReport rep = insert_joint(m, surface, JointInsertion{});
  const Particles& p = m.particles;
  for (size_t k = 0; k < p.size(); ++k) {
    const double h = m.joint->locator.height_above(p.x[k]);
    EXPECT_EQ(p.side[k], h >= 0.0 ? 1 : -1);
    EXPECT_NEAR(p.joint_distance[k], m.joint->distance(p.x[k]), 0.0);
  }
  EXPECT_GT(rep.particles_above, 0u);
  EXPECT_GT(rep.particles_below, 0u);
  EXPECT_GT(rep.bonds_replaced, 0u);
  EXPECT_EQ(m.bonds.size() + rep.bonds_replaced, bonds_before);
  for (const ParallelBond& b : m.bonds) EXPECT_EQ(p.side[b.i], p.side[b.j]);
  // Normals are those of the saw-tooth's two faces, oriented from i's side to j's.
  const double s = std::sin(saw.angle), c = std::cos(saw.angle);
  for (const SmoothJoint& sj : m.smooth_joints) {
    const Vec3 up = p.side[sj.i] < p.side[sj.j] ? sj.normal : Vec3(-sj.normal);
    EXPECT_NEAR(up.z(), c, 1e-9);
    EXPECT_NEAR(std::abs(up.x()), s, 1e-9);
  }
  // After a step, every pair across the joint in the engine's list is a smooth joint.
  m.auto_timestep = true;
  step(m);
  size_t across = 0;
  for (const Pair& q : m.interactions.pairs) {
    if (p.side[q.i] == p.side[q.j]) {
      EXPECT_LT(q.joint, 0);
      continue;
    }
    ++across;
    ASSERT_GE(q.joint, 0);
    EXPECT_LT(q.bond, 0);
  }
  EXPECT_GE(across, rep.smooth_joints);
  // The footprint area: 16 mm x 6 mm of a surface inclined at 20 degrees.
  EXPECT_NEAR(rep.joint_area_m2, 0.012 * 0.004 / c, 0.10 * 0.012 * 0.004 / c);
}

TEST(JointInsertion, RefusesASurfaceThatDoesNotCoverTheSpecimen) {
  Model m = jointed_lattice(12, 4, 8, 5e-4);
  SyntheticSpec plane;
  plane.kind = SyntheticKind::planar;
  plane.length = 0.008;
  plane.width = 0.008;
  plane.resolution = 1e-3;
  try {
    insert_joint(m, make_synthetic_surface(plane), JointInsertion{});
    FAIL() << "a small surface was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not cover"), std::string::npos) << e.what();
  }
}

TEST(JointInsertion, StateFilesCarryTheJointAndContinueBitForBit) {
  Model m = jointed_lattice(8, 4, 8, 5e-4);
  SyntheticSpec plane;
  plane.kind = SyntheticKind::planar;
  plane.length = 0.012;
  plane.width = 0.006;
  plane.resolution = 1e-3;
  JointInsertion spec;
  spec.bonded = true;
  m.material.smooth_joint.tensile_strength = 1e6;
  m.material.smooth_joint.shear_strength = 1e6;
  insert_joint(m, make_synthetic_surface(plane), spec);
  m.particles.v[3] = Vec3(0.01, 0.0, -0.02);
  cycle(m, 20);
  const auto path = std::filesystem::temp_directory_path() / "rj_joint_state.vtp";
  save_model(path, m);
  Model back = load_model(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.joint);
  EXPECT_EQ(back.joint->mesh.triangle_count(), m.joint->mesh.triangle_count());
  ASSERT_EQ(back.smooth_joints.size(), m.smooth_joints.size());
  cycle(m, 30);
  cycle(back, 30);
  for (size_t k = 0; k < m.particles.size(); ++k) ASSERT_EQ(m.particles.x[k], back.particles.x[k]);
  for (size_t k = 0; k < m.smooth_joints.size(); ++k) {
    EXPECT_EQ(m.smooth_joints[k].normal_force, back.smooth_joints[k].normal_force);
    EXPECT_EQ(m.smooth_joints[k].shear_force, back.smooth_joints[k].shear_force);
  }
}

} // namespace
} // namespace rj
