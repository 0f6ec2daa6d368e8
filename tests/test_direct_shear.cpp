// Direct shear tests of jointed specimens against closed-form answers: a planar joint slides
// at tan(phi) without dilation or interlocking, a saw-tooth follows Patton, CNS raises the
// normal stress with the dilation, bonds make the joint stronger until they break.
#include <gtest/gtest.h>

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <unordered_map>

#include "io/atomic_file.hpp"
#include "joint/joint_surface.hpp"
#include "procedure/direct_shear.hpp"
#include "run/shear_run.hpp"
#include "shear_fixtures.hpp"

namespace rj {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

test::JointedBox planar_box() {
  return {"planar-24x6x6", Vec3(0.024, 0.006, 0.006), 4e-4, test::planar_surface(0.030, 0.010),
          false};
}

test::JointedBox sawtooth_box() {
  return {"saw15-16x8x10", Vec3(0.016, 0.008, 0.010), 4e-4,
          test::sawtooth_surface(0.024, 0.012, 15.0, 0.008), false};
}

using test::make_bonds_unbreakable;
using test::mean_diameter;
using test::Result;
using test::shear;

TEST(DirectShear, PlanarJointSlidesAtTanPhiWithoutDilationOrInterlocking) {
  Model m = load_model(test::jointed_box(planar_box()));
  make_bonds_unbreakable(m);
  const double mu = m.material.smooth_joint.friction;
  DirectShear spec;
  spec.normal_stress = 2e6;
  spec.shear_displacement = 10.0 * mean_diameter(m);
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 200;
  const Result r = shear(std::move(m), spec);
  EXPECT_NEAR(r.summary.peak_shear_stress / r.summary.peak_normal_stress, mu, 0.01 * mu);
  EXPECT_NEAR(r.summary.residual_shear_stress / r.summary.residual_normal_stress, mu, 0.01 * mu);
  // No interlocking: once mobilised (after a tenth of a diameter), tau/sigma_n stays at tan phi
  // all the way to 10 diameters.
  for (const ShearRow& row : r.rows) {
    if (row.shear_displacement < 0.01 * spec.shear_displacement) continue;
    EXPECT_NEAR(row.shear_stress / row.normal_stress, mu, 0.01 * mu)
        << "at ds " << row.shear_displacement;
    // The block settles by about 2 um while the shear is mobilised; from a fiftieth of the
    // shear on, |dn| stays under 1% of ds.
    if (row.shear_displacement >= 0.02 * spec.shear_displacement) {
      EXPECT_LT(std::abs(row.normal_displacement), 0.01 * row.shear_displacement)
          << "at ds " << row.shear_displacement;
    }
  }
  EXPECT_LT(std::abs(r.rows.back().normal_displacement), 0.01 * spec.shear_displacement);
}

TEST(DirectShear, SawToothFollowsPattonAndDilatesAtItsAngle) {
  Model m = load_model(test::jointed_box(sawtooth_box()));
  make_bonds_unbreakable(m);
  const double phi = std::atan(m.material.smooth_joint.friction), i = 15.0 * deg;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 2e-3;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 100;
  const Result r = shear(std::move(m), spec);
  const double patton = std::tan(phi + i);
  double joint_tau = 0, joint_sigma = 0, wall_tau = 0, platen_sigma = 0;
  // Unbreakable teeth: once the upper block rides up the faces (after a tenth of the shear),
  // tau/sigma_n stays on Patton's line. (The first few micrometres, while the faces that
  // face away still touch and the platen starts to rise, overshoot it: see docs/joint.md.)
  double sum = 0.0;
  int n = 0;
  for (const ShearRow& row : r.rows) {
    if (row.shear_displacement < 0.1 * spec.shear_displacement) continue;
    EXPECT_NEAR(row.shear_stress / row.normal_stress, patton, 0.03 * patton)
        << "at ds " << row.shear_displacement;
    joint_tau += row.shear_stress, joint_sigma += row.normal_stress;
    wall_tau += row.wall_shear_stress, platen_sigma += row.platen_normal_stress;
    sum += row.shear_stress / row.normal_stress;
    ++n;
  }
  ASSERT_GT(n, 10);
  EXPECT_NEAR(sum / n, patton, 0.03 * patton);
  EXPECT_NEAR(r.summary.peak_dilation_angle, 15.0, 1.0);
  // The box's walls and the platen, an instrument the joint's law does not set, read the same
  // stresses over the mobilised shear within 2%. (Row by row the joint's sigma_n swings about
  // 5% as the block bounces on the teeth, while the platen's holds.)
  RecordProperty("wall_over_joint_tau", std::to_string(wall_tau / joint_tau));
  RecordProperty("platen_over_joint_sigma", std::to_string(platen_sigma / joint_sigma));
  EXPECT_NEAR(wall_tau, joint_tau, 0.02 * joint_tau);
  EXPECT_NEAR(platen_sigma, joint_sigma, 0.02 * joint_sigma);
}

// Quasi-static at the default velocity (5e-5 Rmin per step): the peak, which for unbreakable
// teeth is reached while the upper half speeds up, hardly changes at half the velocity. (At
// 2e-4 Rmin per step with an abrupt start and a lagging platen it was 2.9 MPa against 1.7 MPa
// at half that, for a plateau of 1.0 MPa: see docs/joint.md.)
TEST(DirectShear, HalvingTheVelocityChangesThePeakByLessThanTwoPercent) {
  const Model start = load_model(test::jointed_box(sawtooth_box()));
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 5e-4;
  spec.rows = 50;
  Model a = start;
  make_bonds_unbreakable(a);
  const Result fast = shear(std::move(a), spec);
  spec.step_displacement = 0.5 * 5e-5 * 4e-4; // half the default
  Model b = start;
  make_bonds_unbreakable(b);
  const Result slow = shear(std::move(b), spec);
  RecordProperty("peak_fast_pa", std::to_string(fast.summary.peak_shear_stress));
  RecordProperty("peak_slow_pa", std::to_string(slow.summary.peak_shear_stress));
  EXPECT_NEAR(slow.summary.peak_shear_stress, fast.summary.peak_shear_stress,
              0.02 * slow.summary.peak_shear_stress);
}

// The quasi-static check. Sheared eight times faster than the default, the block is thrown up
// the teeth and the joint carries more than the platen holds at the peak rows: a peak of the
// block's inertia. The check shears again from the consolidated state, more gently, until the
// peak row's inertia is within the bound; the run it ends with is the one shearing at that
// velocity and start-up from the start would give, to the bit, and its peak lies on Patton's
// line.
TEST(DirectShear, TheQuasiStaticCheckShearsAgainWhenThePeakIsTheBlocksInertia) {
  const Model start = load_model(test::jointed_box(sawtooth_box()));
  const double phi = std::atan(start.material.smooth_joint.friction), i = 15.0 * deg;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 5e-4;
  spec.rows = 50;
  spec.step_displacement = 8.0 * 5e-5 * 4e-4;
  for (double bad : {-0.01, 1.0, std::nan("")}) {
    DirectShear wrong = spec;
    wrong.inertia_bound = bad;
    Model z = start;
    EXPECT_THROW(start_direct_shear(z, wrong), std::invalid_argument) << bad;
  }
  Model a = start;
  make_bonds_unbreakable(a);
  ShearProgress checked = start_direct_shear(a, spec);
  run_direct_shear(a, spec, checked);
  const ShearSummary got = summarize_shear(checked.rows, spec);
  ASSERT_GE(checked.restarts, 1);
  EXPECT_LE(got.peak_inertia_ratio, spec.inertia_bound);
  const double patton = spec.normal_stress * std::tan(phi + i);
  EXPECT_NEAR(got.peak_shear_stress, patton, 0.02 * patton);

  DirectShear unchecked = spec;
  unchecked.inertia_bound = 0.0;
  Model c = start;
  make_bonds_unbreakable(c);
  const Result fast = shear(std::move(c), unchecked);
  EXPECT_GT(fast.summary.peak_inertia_ratio, spec.inertia_bound);
  EXPECT_GT(fast.summary.peak_shear_stress, got.peak_shear_stress);

  DirectShear gentle = unchecked;
  gentle.step_displacement = 0.0;
  gentle.velocity = checked.velocity;
  gentle.ramp_displacement = checked.start_up;
  Model b = start;
  make_bonds_unbreakable(b);
  const Result direct = shear(std::move(b), gentle);
  ASSERT_EQ(direct.rows.size(), checked.rows.size());
  for (size_t k = 0; k < direct.rows.size(); ++k) {
    EXPECT_EQ(direct.rows[k].shear_stress, checked.rows[k].shear_stress) << "row " << k;
    EXPECT_EQ(direct.rows[k].normal_displacement, checked.rows[k].normal_displacement)
        << "row " << k;
  }
  RecordProperty("restarts", std::to_string(checked.restarts));
  RecordProperty("peak_fast_pa", std::to_string(fast.summary.peak_shear_stress));
  RecordProperty("peak_checked_pa", std::to_string(got.peak_shear_stress));
}

TEST(DirectShear, ConstantNormalStiffnessRaisesTheNormalStressWithTheDilation) {
  Model m = load_model(test::jointed_box(sawtooth_box()));
  make_bonds_unbreakable(m);
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.normal_stiffness = 2e11; // Pa/m: 0.1 MPa per 0.5 um... 0.2 MPa per micrometre
  spec.shear_displacement = 1e-3;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 50;
  const Result r = shear(std::move(m), spec);
  const ShearRow& last = r.rows.back();
  ASSERT_GT(last.normal_displacement, 1e-4); // it dilates ...
  const double expected = spec.normal_stress + spec.normal_stiffness * last.normal_displacement;
  EXPECT_NEAR(last.normal_stress, expected, 0.02 * expected); // ... and sigma_n follows K dn
  EXPECT_GT(last.normal_stress, 1.5 * spec.normal_stress);
}

// Breakable teeth (the granite's bonds) at a high normal stress: the teeth crack on the faces
// that the upper block rides up, and the peak falls below Patton's line. The teeth are those
// of the Patton test's 15 deg saw-tooth at twice its wavelength, 2.1 mm tall (several grains:
// teeth one grain tall held the line up to 60 MPa), in a box as tall as it is long, so that
// its ends, which carry tau L / H, do not fail first. With the walls' reach, seed 7 peaks at
// 0.983, 0.785 and 0.662 of Patton's line at 40, 60 and 80 MPa (seeds 8 and 9 at 0.992 and
// 0.997 at 40 MPa): the upper branch of the bilinear law begins between 40 and 60 MPa, so the
// test is at 80 MPa. (With touching pairs alone it peaked at 0.62 at 40 MPa: the walls,
// acting through fewer pairs, loaded the teeth at fewer points.) Unbreakable teeth hold the
// line within 0.1%. The cracks judged are those up to the peak: where the strength was lost.
// It runs at the default velocity: at twice it, seed 9 put 76% of its face cracks on the facing
// faces (at the default, seeds 7, 8, 9: 83%, 89%, 82%, and halving the velocity moves their
// peaks by 1.8%, 0.6%, 0.1%).
TEST(DirectShear, BreakableTeethAtHighNormalStressFallBelowPattonAndCrackOnTheFacingFaces) {
  Model m =
      load_model(test::jointed_box({"saw15w16-16x8x16", Vec3(0.016, 0.008, 0.016), 4e-4,
                                    test::sawtooth_surface(0.024, 0.012, 15.0, 0.016), false}));
  const double phi = std::atan(m.material.smooth_joint.friction), i = 15.0 * deg;
  DirectShear spec;
  spec.normal_stress = 80e6;
  spec.shear_displacement = 5e-4;
  spec.rows = 40;
  m.energy.on = true;
  ShearProgress s = start_direct_shear(m, spec);
  run_direct_shear(m, spec, s);
  const ShearSummary summary = summarize_shear(s.rows, spec);
  // The walls' work equals friction + strain + breakage + damping (+ the kinetic energy left)
  // within 2%, on breaking rock at a high normal stress (docs/energy.md).
  const EnergyLedger& e = m.energy;
  RecordProperty("energy_imbalance_over_work", std::to_string(e.imbalance() / e.boundary_work));
  RecordProperty("damping_over_work", std::to_string(e.damping / e.boundary_work));
  RecordProperty("friction_over_work", std::to_string(e.friction / e.boundary_work));
  RecordProperty("breakage_over_work", std::to_string(e.bond_breakage / e.boundary_work));
  EXPECT_LT(std::abs(e.imbalance()), 0.02 * e.boundary_work) << test::budget_terms(e);
  RecordProperty(
      "peak_over_patton",
      std::to_string(summary.peak_shear_stress / (summary.peak_normal_stress * std::tan(phi + i))));
  EXPECT_LT(summary.peak_shear_stress, 0.99 * summary.peak_normal_stress * std::tan(phi + i));
  EXPECT_GT(summary.gouge_particles, 0); // the broken-off grains are gouge
  double peak_time = 0.0, peak = -INFINITY;
  for (const ShearRow& row : s.rows)
    if (row.shear_stress > peak) peak = row.shear_stress, peak_time = s.shear_start_time + row.time;
  // Faces facing the shear (+x) rise along +x: their upward normal has n.x < 0. Count the
  // cracks of the shear up to the peak within two mean diameters of the surface by the face
  // under them, where the rock was when the joint was made (the middle of the bond's
  // particles' reference positions), so that the upper block's teeth, which have moved on by
  // the shear, are judged by the face they were cut along.
  const JointSurface& js = *m.joint;
  const Particles& p = m.particles;
  std::unordered_map<uint32_t, size_t> index;
  for (size_t k = 0; k < p.size(); ++k) index[p.id[k]] = k;
  const double near = 2.0 * mean_diameter(m);
  int facing = 0, away = 0, elsewhere = 0;
  for (size_t k = static_cast<size_t>(s.cracks_before); k < m.cracks.size(); ++k) {
    const Crack& c = m.cracks[k];
    if (c.time < s.shear_start_time || c.time > peak_time) continue;
    const auto ci = index.find(c.id_i), cj = index.find(c.id_j);
    ASSERT_TRUE(ci != index.end() && cj != index.end());
    const Vec3 at = 0.5 * (p.x0[ci->second] + p.x0[cj->second]);
    const auto hit = js.locator.under(at.x(), at.y());
    if (!hit || std::abs(at.z() - hit->z) > near) {
      ++elsewhere;
      continue;
    }
    (hit->normal.x() < 0.0 ? facing : away) += 1;
  }
  RecordProperty("cracks_facing", facing);
  RecordProperty("cracks_away", away);
  ASSERT_GT(facing + away, 20);
  EXPECT_GE(facing, 0.8 * (facing + away)); // of the cracks on the faces, >= 80% on the facing
  EXPECT_GT(facing, 2 * (away + elsewhere))
      << facing << " cracks near faces facing the shear, " << away << " near the others, "
      << elsewhere << " elsewhere";
}

// The same breakable teeth at a low normal stress ride up without breaking through: the peak
// stays on Patton's line tan(phi + i), the lower branch of his bilinear law, while at 40 MPa
// (above) it falls below it.
TEST(DirectShear, BreakableTeethAtLowNormalStressFollowPatton) {
  Model m =
      load_model(test::jointed_box({"saw15w16-16x8x16", Vec3(0.016, 0.008, 0.016), 4e-4,
                                    test::sawtooth_surface(0.024, 0.012, 15.0, 0.016), false}));
  const double phi = std::atan(m.material.smooth_joint.friction), i = 15.0 * deg;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 5e-4;
  spec.step_displacement = 1e-4 * 4e-4;
  spec.rows = 40;
  const Result r = shear(std::move(m), spec);
  const double patton = r.summary.peak_normal_stress * std::tan(phi + i);
  RecordProperty("peak_over_patton", std::to_string(r.summary.peak_shear_stress / patton));
  EXPECT_NEAR(r.summary.peak_shear_stress, patton, 0.03 * patton);
}

TEST(DirectShear, BondedJointPeaksAboveTheUnbondedOneAndFallsToItsResidual) {
  const Model start = load_model(test::jointed_box(planar_box()));
  DirectShear spec;
  spec.normal_stress = 2e6;
  spec.shear_displacement = 1.5e-3;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 60;
  Model plain = start;
  make_bonds_unbreakable(plain);
  const Result unbonded = shear(std::move(plain), spec);
  Model glued = start;
  make_bonds_unbreakable(glued);
  for (SmoothJoint& sj : glued.smooth_joints) {
    sj.bonded = true;
    sj.state = JointState::bonded;
    sj.tensile_strength = glued.material.smooth_joint.tensile_strength;
    sj.shear_strength = glued.material.smooth_joint.shear_strength;
  }
  const Result bonded = shear(std::move(glued), spec);
  RecordProperty("peak_unbonded_pa", std::to_string(unbonded.summary.peak_shear_stress));
  RecordProperty("peak_bonded_pa", std::to_string(bonded.summary.peak_shear_stress));
  RecordProperty("residual_ratio_unbonded",
                 std::to_string(unbonded.summary.residual_shear_stress /
                                unbonded.summary.residual_normal_stress));
  RecordProperty("residual_ratio_bonded", std::to_string(bonded.summary.residual_shear_stress /
                                                         bonded.summary.residual_normal_stress));
  // The unbonded curve is flat within 1% (the planar test), so 5% above it is the bonds'.
  EXPECT_GT(bonded.summary.peak_shear_stress, 1.05 * unbonded.summary.peak_shear_stress);
  EXPECT_GT(bonded.summary.cracks_on_joint, 0);
  EXPECT_NEAR(bonded.summary.residual_shear_stress / bonded.summary.residual_normal_stress,
              unbonded.summary.residual_shear_stress / unbonded.summary.residual_normal_stress,
              0.03 * unbonded.summary.residual_shear_stress /
                  unbonded.summary.residual_normal_stress);
}

// The joint lets go in the middle of the shear (its stiffness is switched off, as when the
// block loses contact): the test stops with an instability once the rows without load span
// more than a mean radius of shear, and reports no strength from what follows.
TEST(DirectShear, StopsWithAnInstabilityWhenTheJointLosesItsLoad) {
  Model m = load_model(test::jointed_box(planar_box()));
  make_bonds_unbreakable(m);
  DirectShear spec;
  spec.normal_stress = 2e6;
  spec.shear_displacement = 1.5e-3;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 61; // a row every 25 um
  spec.ramp_displacement = 2e-5;
  const double radius = 0.5 * mean_diameter(m);
  ShearProgress s = start_direct_shear(m, spec);
  ShearEvents ev;
  ev.row = [&](const ShearRow&) {
    if (s.rows_done == 10) m.material.smooth_joint.normal_stiffness = 0.0;
  };
  try {
    run_direct_shear(m, spec, s, ev);
    FAIL() << "no instability reported";
  } catch (const ShearInstability& e) {
    EXPECT_NE(std::string(e.what()).find("lost its load"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(s.rows[9].normal_stress, spec.normal_stress, 0.02 * spec.normal_stress);
  // Stopped at the first row more than a radius past the first unloaded row (the 11th).
  const double first = s.rows[10].shear_displacement;
  EXPECT_LT(s.rows[10].normal_stress, 0.05 * spec.normal_stress);
  EXPECT_GT(s.rows.back().shear_displacement - first, radius);
  EXPECT_LE(s.rows[s.rows.size() - 2].shear_displacement - first, radius);
  EXPECT_NE(s.phase, ShearProgress::Phase::done);
}

// Breaking teeth, gouge, contacts made and lost, clusters' damping frames found again: the
// same curve and the same final state bit for bit on one thread and on two.
TEST(DirectShear, BreakingTeethGiveTheSameRunOnOneAndTwoThreads) {
  Model start = load_model(test::jointed_box(sawtooth_box()));
  for (ParallelBond& b : start.bonds) b.tensile_strength *= 0.03, b.shear_strength *= 0.03;
  DirectShear spec;
  spec.normal_stress = 1e6;
  spec.shear_displacement = 2e-4;
  spec.step_displacement = 2e-4 * 4e-4;
  spec.rows = 20;
  spec.ramp_displacement = 5e-5;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Result one = shear(start, spec);
  omp_set_num_threads(2);
  const Result two = shear(start, spec);
  omp_set_num_threads(saved);
  ASSERT_GT(one.model.particles.size() + one.model.interactions.pairs.size(), 4096u); // parallel
  ASSERT_GT(one.rows.back().gouge_particles, 0);
  ASSERT_GT(one.summary.cracks_tension + one.summary.cracks_shear, 50);
  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (size_t k = 0; k < one.rows.size(); ++k) {
    EXPECT_EQ(one.rows[k].shear_stress, two.rows[k].shear_stress) << k;
    EXPECT_EQ(one.rows[k].normal_stress, two.rows[k].normal_stress) << k;
    EXPECT_EQ(one.rows[k].wall_shear_stress, two.rows[k].wall_shear_stress) << k;
    EXPECT_EQ(one.rows[k].gouge_particles, two.rows[k].gouge_particles) << k;
  }
  ASSERT_EQ(one.model.particles.size(), two.model.particles.size());
  for (size_t k = 0; k < one.model.particles.size(); ++k) {
    ASSERT_EQ(one.model.particles.x[k], two.model.particles.x[k]) << k;
    ASSERT_EQ(one.model.particles.side[k], two.model.particles.side[k]) << k;
  }
}

TEST(DirectShear, ResumedRunEqualsTheUninterruptedOne) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("rj_resume_" + std::to_string(::getpid()));
  fs::remove_all(base);
  ShearRunOptions o;
  o.specimen = test::jointed_box(sawtooth_box());
  o.normal_stresses = {1e6};
  o.test.shear_displacement = 2e-4;
  o.test.step_displacement = 2e-4 * 4e-4;
  o.test.rows = 20;
  o.test.ramp_displacement = 2e-5;
  // One pass through the checkpoint: this abrupt start fails the quasi-static check, whose
  // restarts across a checkpoint are the next test's.
  o.test.inertia_bound = 0.0;
  o.frames = 2;
  o.energy = true;
  const ShearOutcome whole = run_shear(o, base / "whole");
  ASSERT_TRUE(whole.finished);
  const ShearOutcome first = run_shear(o, base / "parts", {}, 3500); // stops mid-shear
  ASSERT_FALSE(first.finished);
  // The checkpoint is one unit: a state named by its step, and the progress that names it.
  const nlohmann::json progress =
      nlohmann::json::parse(read_file(base / "parts" / "checkpoint.json"));
  const std::string state = progress.at("state").get<std::string>();
  EXPECT_EQ(state, "checkpoint-" + std::to_string(first.stopped_at_step) + ".vtp");
  EXPECT_EQ(load_model(base / "parts" / state).step, progress.at("step").get<int64_t>());
  // A progress joined to a state of another step is refused, naming both steps.
  fs::copy(base / "parts", base / "mismatch");
  nlohmann::json wrong = progress;
  wrong["step"] = progress.at("step").get<int64_t>() - 100;
  write_file_atomic(base / "mismatch" / "checkpoint.json", wrong.dump());
  try {
    resume_shear(base / "mismatch");
    ADD_FAILURE() << "a checkpoint of two steps was resumed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt checkpoint (the progress is of step"),
              std::string::npos)
        << e.what();
  }
  const ShearOutcome rest = resume_shear(base / "parts");
  ASSERT_TRUE(rest.finished);
  EXPECT_FALSE(rest.finished_before);
  EXPECT_EQ(read_file(base / "whole" / "curve.csv"), read_file(base / "parts" / "curve.csv"));
  const Model a = load_model(base / "whole" / "final.vtp"),
              b = load_model(base / "parts" / "final.vtp");
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (size_t k = 0; k < a.particles.size(); ++k) ASSERT_EQ(a.particles.x[k], b.particles.x[k]);
  EXPECT_EQ(a.step, b.step);
  // The energy budget goes through the checkpoint: the same to the last digit, and closed.
  const auto energy_of = [](const fs::path& summary) {
    return nlohmann::json::parse(read_file(summary)).at("energy");
  };
  const nlohmann::json ea = energy_of(base / "whole" / "summary.json"),
                       eb = energy_of(base / "parts" / "summary.json");
  EXPECT_EQ(ea, eb);
  EXPECT_GT(ea.at("boundary_work_j").get<double>(), 0.0);
  EXPECT_LT(std::abs(ea.at("relative_imbalance").get<double>()), 0.02);
  EXPECT_FALSE(fs::exists(base / "parts" / state));
  EXPECT_FALSE(fs::exists(base / "parts" / "checkpoint.json"));
  EXPECT_TRUE(fs::exists(base / "parts" / "frames.pvd"));
  // Resuming a finished run says so and changes nothing.
  const ShearOutcome again = resume_shear(base / "parts");
  EXPECT_TRUE(again.finished && again.finished_before);
  EXPECT_EQ(read_file(base / "whole" / "curve.csv"), read_file(base / "parts" / "curve.csv"));
  fs::remove_all(base);
}

// The quasi-static check across a checkpoint: the run stopped before the check shears again
// keeps the consolidated state beside its checkpoint, and the resumed run begins again from
// it as the uninterrupted one did, to the same curve.
TEST(DirectShear, AResumedRunShearsAgainFromTheSameConsolidatedState) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("rj_qs_resume_" + std::to_string(::getpid()));
  fs::remove_all(base);
  ShearRunOptions o;
  o.specimen = test::jointed_box(sawtooth_box());
  o.normal_stresses = {1e6};
  o.test.shear_displacement = 5e-4;
  o.test.step_displacement = 8.0 * 5e-5 * 4e-4;
  o.test.rows = 50;
  const ShearOutcome whole = run_shear(o, base / "whole");
  ASSERT_TRUE(whole.finished);
  const nlohmann::json summary = nlohmann::json::parse(read_file(base / "whole" / "summary.json"));
  ASSERT_GE(summary.at("restarts").get<int>(), 1);
  EXPECT_TRUE(summary.at("quasi_static").get<bool>());
  const ShearOutcome first = run_shear(o, base / "parts", {}, 3500);
  ASSERT_FALSE(first.finished);
  const nlohmann::json progress =
      nlohmann::json::parse(read_file(base / "parts" / "checkpoint.json"));
  ASSERT_TRUE(progress.contains("restart_point"));
  EXPECT_LT(progress.at("restarts").get<int>(), summary.at("restarts").get<int>());
  ASSERT_TRUE(fs::exists(base / "parts" / "consolidated.vtp"));
  // Without its consolidated state the checkpoint is refused, naming the file.
  fs::copy(base / "parts", base / "lost");
  fs::remove(base / "lost" / "consolidated.vtp");
  try {
    resume_shear(base / "lost");
    ADD_FAILURE() << "a checkpoint without its consolidated state was resumed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("consolidated.vtp is missing"), std::string::npos)
        << e.what();
  }
  const ShearOutcome rest = resume_shear(base / "parts");
  ASSERT_TRUE(rest.finished);
  EXPECT_EQ(read_file(base / "whole" / "curve.csv"), read_file(base / "parts" / "curve.csv"));
  EXPECT_EQ(summary, nlohmann::json::parse(read_file(base / "parts" / "summary.json")));
  EXPECT_FALSE(fs::exists(base / "parts" / "consolidated.vtp"));
  fs::remove_all(base);
}

} // namespace
} // namespace rj
