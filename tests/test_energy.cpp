// The energy budget (Model::energy) against closed forms, then closed on shear tests: the work
// of the walls equals what the model stores and dissipates, each term measured on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "state/model_state.hpp"
#include "model_fixtures.hpp"
#include "procedure/direct_shear.hpp"
#include "shear_fixtures.hpp"
#include "solve/cycle.hpp"

namespace rj {
namespace {

constexpr double pi = std::numbers::pi;

// A bonded pair set vibrating in stretch, shear, twist and bending, without damping: the
// budget holds its kinetic energy as it started, no work comes in, nothing is dissipated, and
// the strain energy is that of the bond's four springs.
TEST(EnergyBudget, UndampedBondedPairKeepsItsEnergyInItsFourSprings) {
  const double r = 1e-3;
  Model m = test::two_spheres(r, r, 2 * r + 1e-6, test::stiff_rock());
  test::add_bond(m, 0, 1, 1e300, 1e300);
  m.particles.v[1] = Vec3(2e-4, -1e-4, 1e-3);
  m.particles.w[1] = Vec3(0.3, 0.2, -0.5);
  m.energy.on = true;
  rebuild_neighbors(m, false);
  m.auto_timestep = false;
  m.dt = 1e-3 * m.critical_dt;
  const double e0 = 0.5 * (m.particles.mass[1] * m.particles.v[1].squaredNorm() +
                           m.particles.inertia[1] * m.particles.w[1].squaredNorm());
  double worst = 0.0, strain_max = 0.0;
  for (int n = 0; n < 20000; ++n) {
    step(m);
    const EnergyLedger& e = m.energy;
    worst = std::max(worst, std::abs(e.kinetic + e.strain - e0) / e0);
    strain_max = std::max(strain_max, e.strain);
  }
  const BondSection s(m.material.bond, r, r);
  const ParallelBond& b = m.bonds[0];
  const double springs = b.normal_force * b.normal_force / (2 * s.kn * s.area) +
                         b.shear_force.squaredNorm() / (2 * s.ks * s.area) +
                         b.twist_moment * b.twist_moment / (2 * s.ks * s.polar) +
                         b.bending_moment.squaredNorm() / (2 * s.kn * s.inertia);
  EXPECT_NEAR(m.energy.strain, springs, 1e-12 * e0);
  EXPECT_GT(strain_max, 0.25 * e0); // it did vibrate through its springs
  // Stretch alone keeps the energy to 1e-6 (Dynamics.UndampedBondedOscillationKeepsEnergy); a
  // spinning pair also turns its contact plane, which the solver does to first order in the
  // step's rotation (ContactKinematics::rotate_with_plane): 1.7e-4 over these 20,000 steps.
  RecordProperty("worst_relative_energy_error", std::to_string(worst));
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(m.energy.boundary_work, 0.0);
  EXPECT_EQ(m.energy.friction, 0.0);
  EXPECT_EQ(m.energy.damping, 0.0);
  EXPECT_LT(std::abs(m.energy.imbalance()), 1e-3 * e0);
}

// A sphere dropped onto a plane with local damping comes to rest: gravity did m g h of work
// (h from the start and end heights), which damping took, but the contact's strain energy,
// within 1%.
TEST(EnergyBudget, DampedDropOntoAWallDissipatesGravitysWork) {
  const double r = 1e-3;
  Material mat = test::stiff_rock();
  mat.damping = 0.7;
  Model m;
  m.material = mat;
  m.particles.add(Vec3(0, 0, r + 2e-4), r, mat.density);
  m.walls.push_back(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ()));
  m.gravity = Vec3(0, 0, -9.81);
  m.energy.on = true;
  const double z0 = m.particles.x[0].z();
  cycle(m, 200000);
  const EnergyLedger& e = m.energy;
  const double weight = mat.density * 4.0 / 3.0 * pi * r * r * r * 9.81;
  const double work = weight * (z0 - m.particles.x[0].z());
  EXPECT_LT(std::abs(m.particles.v[0].z()), 1e-6); // at rest
  EXPECT_NEAR(e.boundary_work, work, 1e-3 * work);
  EXPECT_NEAR(e.damping, work - e.strain, 0.01 * work);
  EXPECT_LT(std::abs(e.imbalance()), 0.01 * work);
  EXPECT_GT(e.strain, 0.0);
}

using test::make_bonds_unbreakable;
using test::mean_diameter;

double shared_area(const ShearProgress& s, const ShearRow& row) {
  return (s.lower_length - row.shear_displacement) * s.width;
}

// A planar joint slid at constant normal load: past mobilisation, every joule the walls put in
// is dissipated by friction on the joint, tau A ds (tau, A and ds measured at the box's walls)
// within 2%; and the budget closes within 2% over the whole test.
TEST(EnergyBudget, SlidingPlanarJointDissipatesTheWallsWorkByFriction) {
  Model m = load_model(test::jointed_box({"planar-24x6x6", Vec3(0.024, 0.006, 0.006), 4e-4,
                                          test::planar_surface(0.030, 0.010), false}));
  make_bonds_unbreakable(m);
  DirectShear spec;
  spec.normal_stress = 2e6;
  spec.shear_displacement = 2.0 * mean_diameter(m);
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 100;
  m.energy.on = true;
  ShearProgress s = start_direct_shear(m, spec);
  double friction_from = 0.0, work_from = 0.0, walls = 0.0, previous_ds = 0.0;
  ShearEvents events;
  events.row = [&](const ShearRow& row) {
    if (row.shear_displacement < 0.5 * spec.shear_displacement) {
      friction_from = m.energy.friction;
      work_from = m.energy.boundary_work;
    } else {
      walls += row.wall_shear_stress * shared_area(s, row) * (row.shear_displacement - previous_ds);
    }
    previous_ds = row.shear_displacement;
  };
  run_direct_shear(m, spec, s, events);
  const EnergyLedger& e = m.energy;
  const double friction = e.friction - friction_from, work = e.boundary_work - work_from;
  RecordProperty("friction_over_wall_work", std::to_string(friction / walls));
  RecordProperty("imbalance_over_work", std::to_string(e.imbalance() / e.boundary_work));
  EXPECT_NEAR(friction, walls, 0.02 * walls);
  EXPECT_NEAR(work, walls, 0.02 * walls);
  EXPECT_LT(std::abs(e.imbalance()), 0.02 * e.boundary_work);
}

// Teeth that break (the granite's bonds at 3% of their strength, 1 MPa): the walls' work
// equals friction + strain energy + bond breakage + damping (+ the little kinetic energy left)
// within 2%, every term of it present.
TEST(EnergyBudget, BreakingTeethCloseTheBudgetWithinTwoPercent) {
  Model m =
      load_model(test::jointed_box({"saw15-16x8x10", Vec3(0.016, 0.008, 0.010), 4e-4,
                                    test::sawtooth_surface(0.024, 0.012, 15.0, 0.008), false}));
  for (ParallelBond& b : m.bonds) b.tensile_strength *= 0.03, b.shear_strength *= 0.03;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 4e-4;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 20;
  spec.ramp_displacement = 5e-5;
  m.energy.on = true;
  ShearProgress s = start_direct_shear(m, spec);
  run_direct_shear(m, spec, s);
  const EnergyLedger& e = m.energy;
  RecordProperty("boundary_work_J", std::to_string(e.boundary_work));
  RecordProperty("friction_J", std::to_string(e.friction));
  RecordProperty("bond_breakage_J", std::to_string(e.bond_breakage));
  RecordProperty("damping_J", std::to_string(e.damping));
  RecordProperty("strain_change_J", std::to_string(e.strain - e.strain_start));
  RecordProperty("imbalance_over_work", std::to_string(e.imbalance() / e.boundary_work));
  ASSERT_GT(m.cracks.size(), 50u);
  EXPECT_GT(e.friction, 0.0);
  EXPECT_GT(e.bond_breakage, 0.0);
  EXPECT_GT(e.damping, 0.0);
  EXPECT_LT(std::abs(e.imbalance()), 0.02 * e.boundary_work)
      << test::budget_terms(e);
}

// The budget is part of the state: a run saved and read back carries it on unchanged.
TEST(EnergyBudget, StateFileKeepsTheBudget) {
  const double r = 1e-3;
  Model m = test::two_spheres(r, r, 2 * r - 1e-6, test::stiff_rock());
  m.energy.on = true;
  m.particles.v[1] = Vec3(1e-3, 0, 0);
  cycle(m, 100);
  const auto file = std::filesystem::temp_directory_path() / "rj-energy-state.vtp";
  save_model(file, m);
  const Model back = load_model(file);
  std::filesystem::remove(file);
  EXPECT_TRUE(back.energy.on);
  EXPECT_EQ(back.energy.started, m.energy.started);
  EXPECT_EQ(back.energy.friction, m.energy.friction);
  EXPECT_EQ(back.energy.strain, m.energy.strain);
  EXPECT_EQ(back.energy.kinetic_start, m.energy.kinetic_start);
  EXPECT_EQ(back.energy.imbalance(), m.energy.imbalance());
}

} // namespace
} // namespace rj
