// Engine-level checks: contact detection against brute force, determinism across thread
// counts, bit-identical restart through a state file, and clear errors on bad state files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <omp.h>

#include "detect/neighbor_pairs.hpp"
#include "model/random.hpp"
#include "model_compare.hpp"
#include "model_fixtures.hpp"
#include "procedure/benchmark.hpp"
#include "procedure/bonding.hpp"
#include "procedure/compression.hpp"
#include "procedure/pack.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"
#include "solve/timestep.hpp"
#include "state/model_state.hpp"

using namespace rj;

namespace {

std::filesystem::path temp_dir() {
  return test::scratch_dir("rj_test_engine");
}

// A bonded packing of about 3,000 particles, made once; each test copies it.
const Model& bonded_packing() {
  static const Model model = test::packing_under_fast_compression(0.3e-3);
  return model;
}

using test::expect_identical;

} // namespace

TEST(Detection, VerletListHoldsExactlyTheBruteForceContacts) {
  Model m;
  m.material = benchmark_material();
  Random rnd(3);
  const double L = 0.03;
  for (int k = 0; k < 5000; ++k)
    m.particles.add(Vec3(rnd.uniform(0, L), rnd.uniform(0, L), rnd.uniform(0, L)),
                    rnd.uniform(0.6e-3, 1.0e-3), m.material.density);
  m.skin = 0.2e-3;
  int rebuilds = 0;
  for (int round = 0; round < 60; ++round) {
    if (update_neighbors(m)) ++rebuilds;
    // Touching pairs from the Verlet list (by ids, since rebuilds reorder particles) ...
    const Particles& p = m.particles;
    std::vector<std::pair<uint32_t, uint32_t>> listed, brute;
    for (const Pair& q : m.interactions.pairs) {
      const double reach = p.r[q.i] + p.r[q.j];
      if ((p.x[q.i] - p.x[q.j]).squaredNorm() < reach * reach)
        listed.push_back(std::minmax(p.id[q.i], p.id[q.j]));
    }
    // ... equal those of testing every pair.
    for (const auto& [i, j] : brute_force_pairs(p.x, p.r, 0.0))
      brute.push_back(std::minmax(p.id[i], p.id[j]));
    std::sort(listed.begin(), listed.end());
    std::sort(brute.begin(), brute.end());
    ASSERT_GT(brute.size(), 1000u);
    ASSERT_EQ(listed, brute) << "round " << round;
    // The list itself equals brute force at the build positions, skin included.
    if (round % 10 == 0) {
      std::vector<std::pair<uint32_t, uint32_t>> near, all;
      for (const Pair& q : m.interactions.pairs) near.push_back(std::minmax(q.i, q.j));
      for (const auto& pr : brute_force_pairs(p.x_ref, p.r, m.skin)) all.push_back(pr);
      std::sort(near.begin(), near.end());
      ASSERT_EQ(near, all);
    }
    // Random moves of up to a fifth of the skin.
    for (size_t k = 0; k < p.size(); ++k)
      m.particles.x[k] +=
          Vec3(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)) * 0.04e-3;
  }
  EXPECT_GT(rebuilds, 5);
}

// Each thread takes a run of consecutive blocks, split by measured times: the runs' ends
// fall elsewhere with each thread count and from step to step, and with more threads than
// the step has units some threads have none.
TEST(Determinism, AnyThreadCountGivesIdenticalStates) {
  Model one = bonded_packing();
  ASSERT_GT(one.particles.size() + one.interactions.pairs.size(), 4096u); // parallel path
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  cycle(one, 1000);
  EXPECT_GT(platen_stress(one), 1e6);
  const int units = static_cast<int>(one.interactions.block_begin.size() - 1) / 2 + 1;
  for (int threads : {2, 3, units + 2}) {
    Model many = bonded_packing();
    omp_set_num_threads(threads);
    cycle(many, 1000);
    SCOPED_TRACE(threads);
    expect_identical(one, many);
  }
  omp_set_num_threads(saved);
}

TEST(Restart, SaveLoadContinuesBitForBit) {
  Model straight = bonded_packing(), resumed = bonded_packing();
  cycle(straight, 2000);
  ASSERT_GT(straight.cracks.size(), 0u) << "the test should break bonds";
  cycle(resumed, 1000);
  const auto file = temp_dir() / "restart.vtp";
  save_model(file, resumed);
  Model loaded = load_model(file);
  cycle(loaded, 1000);
  expect_identical(straight, loaded);
}

// The same with the top platen a curved jaw (the Brazilian test's): its radius and arc are
// part of the state.
TEST(Restart, CurvedJawSavesAndContinuesBitForBit) {
  Model straight = bonded_packing();
  for (Wall& w : straight.walls)
    if (w.normal.z() < -0.5) {
      Wall jaw =
          Wall::jaw(w.name, Vec3(0.013, 0.013, w.point.z()), w.normal, Vec3::UnitY(), 0.04, 0.3);
      jaw.velocity = w.velocity, jaw.area = w.area;
      w = jaw;
    }
  invalidate_neighbors(straight);
  Model resumed = straight;
  cycle(straight, 1600);
  cycle(resumed, 800);
  const auto file = temp_dir() / "restart-jaw.vtp";
  save_model(file, resumed);
  Model loaded = load_model(file);
  ASSERT_EQ(loaded.walls.size(), straight.walls.size());
  for (size_t w = 0; w < loaded.walls.size(); ++w) {
    EXPECT_EQ(loaded.walls[w].jaw_radius, straight.walls[w].jaw_radius);
    EXPECT_EQ(loaded.walls[w].jaw_half_angle, straight.walls[w].jaw_half_angle);
  }
  cycle(loaded, 800);
  expect_identical(straight, loaded);
}

TEST(StateFile, BadFilesGiveOneClearError) {
  const auto dir = temp_dir();
  Model m = bonded_packing();
  const auto good = dir / "good.vtp";
  save_model(good, m);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  auto write = [&](const std::string& name, const std::string& data) {
    std::ofstream(dir / name, std::ios::binary) << data;
    return dir / name;
  };
  auto message = [](const std::filesystem::path& f) {
    try {
      load_model(f);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing.vtp").find("no such file"), std::string::npos);
  for (size_t cut : {size_t{10}, bytes.size() / 3, bytes.size() - 100}) {
    const std::string msg = message(write("cut.vtp", bytes.substr(0, cut)));
    EXPECT_NE(msg, "no error");
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  std::string flipped = bytes;
  flipped[bytes.size() - 500] ^= 0x40;
  EXPECT_NE(message(write("flip.vtp", flipped)), "no error");
  EXPECT_NE(message(write("text.vtp", "solid cube\nendsolid\n")), "no error");
  // A valid VTK file that is not a model state.
  vtk::PolyData surface;
  surface.points = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  surface.polys.connectivity = {0, 1, 2};
  surface.polys.offsets = {3};
  vtk::write_vtp(dir / "surface.vtp", surface);
  EXPECT_NE(message(dir / "surface.vtp").find("not a rockjoint model state"), std::string::npos);
  std::filesystem::remove_all(dir);
}

namespace {

// Peak kinetic energy of the undamped bonded block over a fixed span of time, run with the
// given fraction of the critical step, from a small random kick.
double peak_kinetic_energy(double fraction_of_critical) {
  Model m = bonded_packing();
  for (Wall& w : m.walls) w.velocity.setZero();
  m.material.damping = 0.0; // no damping to hide a growing mode
  rebuild_neighbors(m, false);
  const double crit = m.critical_dt;
  set_timestep(m, fraction_of_critical * crit);
  Random rnd(11);
  for (Vec3& v : m.particles.v)
    v = Vec3(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)) * 1e-3;
  double peak = 0;
  const int steps = static_cast<int>(1500 / fraction_of_critical);
  for (int s = 0; s < steps; ++s) {
    step(m);
    if (s % 10 == 0) {
      double e = 0;
      for (size_t k = 0; k < m.particles.size(); ++k)
        e += m.particles.mass[k] * m.particles.v[k].squaredNorm() +
             m.particles.inertia[k] * m.particles.w[k].squaredNorm();
      peak = std::max(peak, 0.5 * e);
    }
    if (!std::isfinite(peak) || peak > 1e3) break;
  }
  return peak;
}

} // namespace

TEST(TimeStep, BondedBlockIsStableAtTheCriticalStep) {
  // Released locked-in strain energy and the kick give the same peak whatever the step,
  // as long as the step is stable; an unstable one grows without bound.
  const double at_critical = peak_kinetic_energy(1.0);
  const double at_quarter = peak_kinetic_energy(0.25);
  RecordProperty("peak_energy_ratio", std::to_string(at_critical / at_quarter));
  EXPECT_TRUE(std::isfinite(at_critical));
  EXPECT_NEAR(at_critical / at_quarter, 1.0, 0.2);
}
