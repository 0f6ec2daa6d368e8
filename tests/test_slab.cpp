// A model cut into slabs (solve/slab.hpp), each stepped by a process of its own, gives the
// whole model's steps bit for bit. The processes here are threads of one process, linked by
// an in-process stand-in for MPI; tests/scripts/slabs.sh runs the same over MPI ranks.
#include <gtest/gtest.h>

#include <barrier>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <omp.h>
#include <thread>

#include "detect/neighbor_pairs.hpp"
#include "model_compare.hpp"
#include "model_fixtures.hpp"
#include "procedure/benchmark.hpp"
#include "procedure/bonding.hpp"
#include "procedure/compression.hpp"
#include "procedure/pack.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"
#include "solve/slab.hpp"
#include "state/model_state.hpp"

using namespace rj;

namespace {

std::filesystem::path temp_dir() {
  return test::scratch_dir("rj_test_slab");
}

// A bonded packing of about 3,000 particles compressed between platens fast enough that bonds
// break and the lists are built again within 2,000 steps; made once, each test copies it. A
// few dozen bonds join particles farther apart along the long axis than a layer of cells, so
// that their pairs reach beyond the next layer (in rj-bench's packings a few do).
const Model& bonded_packing() {
  static const Model model = [] {
    Model m = test::packing_under_fast_compression(0.3e-3);
    const Particles& p = m.particles;
    const double rmax = *std::max_element(p.r.begin(), p.r.end());
    int long_bonds = 0;
    for (const auto& [i, j] : neighbor_pairs(p.x, p.r, 2.0e-3)) {
      const Vec3 d = p.x[j] - p.x[i];
      if (std::abs(d.z()) < 2.0 * rmax + 0.5e-3 || long_bonds == 400) continue;
      ParallelBond bond;
      bond.i = i, bond.j = j;
      bond.tensile_strength = m.material.bond.tensile_mean;
      bond.shear_strength = m.material.bond.shear_mean;
      m.bonds.push_back(bond);
      ++long_bonds;
    }
    invalidate_neighbors(m);
    update_neighbors(m);
    return m;
  }();
  return model;
}

// count processes as threads, with MPI's two operations between them.
class InProcessLinks {
public:
  explicit InProcessLinks(int count)
      : count_(count), meet_(count), to_previous_(count), to_next_(count), posted_(count) {}

  SlabLinks links(int index) {
    SlabLinks l;
    l.index = index;
    l.count = count_;
    l.swap_with_neighbours = [this, index](const std::vector<double>& to_previous,
                                           const std::vector<double>& to_next) {
      to_previous_[index] = to_previous;
      to_next_[index] = to_next;
      meet_.arrive_and_wait();
      std::pair<std::vector<double>, std::vector<double>> got;
      if (index > 0) got.first = to_next_[index - 1];
      if (index + 1 < count_) got.second = to_previous_[index + 1];
      meet_.arrive_and_wait();
      return got;
    };
    l.gather_all = [this, index](const std::vector<char>& mine) {
      posted_[index] = mine;
      meet_.arrive_and_wait();
      std::vector<std::vector<char>> all = posted_;
      meet_.arrive_and_wait();
      return all;
    };
    return l;
  }

private:
  int count_;
  std::barrier<> meet_;
  std::vector<std::vector<double>> to_previous_, to_next_;
  std::vector<std::vector<char>> posted_;
};

// The whole model after `steps` steps of `count` slabs, one thread each, as slab 0 gathers it.
Model stepped_in_slabs(const Model& whole, int count, int64_t steps) {
  InProcessLinks links(count);
  Model result;
  std::vector<std::thread> processes;
  for (int k = 0; k < count; ++k)
    processes.emplace_back([&, k] {
      omp_set_num_threads(1);
      const SlabLinks l = links.links(k);
      Slab slab = cut_slab(whole, k, count);
      cycle(slab, l, steps);
      Model gathered = gather_whole(slab, l);
      if (k == 0) result = std::move(gathered);
    });
  for (std::thread& t : processes) t.join();
  return result;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The model after `steps` steps in one process on one thread.
Model stepped_whole(const Model& start, int64_t steps) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Model m = start;
  cycle(m, steps);
  omp_set_num_threads(saved);
  return m;
}

// The bytes of the model's state file.
std::string state_bytes(const Model& m, const std::string& name) {
  const auto file = temp_dir() / name;
  save_model(file, m);
  return file_bytes(file);
}

} // namespace

// 2,000 steps of a bonded compression, with bonds breaking and the lists built again on the
// way: in 2 and in 4 slabs, the particles' motion, every bond's forces, the cracks in their
// order and the platens are those of the whole model to the bit, and the gathered model's
// state file is the whole model's, byte for byte.
TEST(Slabs, TwoAndFourSlabsStepAsTheWholeModelBitForBit) {
  const Model& start = bonded_packing();
  const Model one = stepped_whole(start, 2000);
  ASSERT_GT(one.cracks.size(), 20u) << "the test should break bonds";
  ASSERT_GT(one.last_build_step, 0) << "the test should build the lists again";
  const Interactions& in = start.interactions;
  ASSERT_GT(in.pairs.size(), in.block_pairs.back() + 10)
      << "the test should have pairs beyond the next layer";
  size_t far = 0;
  for (int k = 0; k < 4; ++k) far += cut_slab(start, k, 4).far_ghosts.size();
  ASSERT_GT(far, 0u) << "the test should have pairs that reach into the slab after the next";
  const std::string reference = state_bytes(one, "whole.vtp");

  for (int count : {2, 4}) {
    SCOPED_TRACE(count);
    const Model many = stepped_in_slabs(start, count, 2000);
    test::expect_identical(many, one);
    EXPECT_TRUE(state_bytes(many, "slabs" + std::to_string(count) + ".vtp") == reference)
        << "the state files differ";
  }
}

// A state that 4 slabs wrote (gathered) reads back into one process, which continues as if
// the whole model had stepped there from the start; and the other way round.
TEST(Slabs, AStateWrittenByFourSlabsContinuesInOneProcessAndBack) {
  const Model& start = bonded_packing();
  const std::string reference = state_bytes(stepped_whole(start, 2000), "straight.vtp");

  const auto half = temp_dir() / "four-slabs-1000.vtp";
  save_model(half, stepped_in_slabs(start, 4, 1000));
  EXPECT_TRUE(state_bytes(stepped_whole(load_model(half), 1000), "resumed.vtp") == reference)
      << "4 slabs, then one process";

  const auto one_half = temp_dir() / "one-1000.vtp";
  save_model(one_half, stepped_whole(start, 1000));
  EXPECT_TRUE(state_bytes(stepped_in_slabs(load_model(one_half), 4, 1000),
                          "resumed-in-slabs.vtp") == reference)
      << "one process, then 4 slabs";
}

// Each slab holds about its share of the pairs and particles, and begins at an odd block.
TEST(Slabs, SlabsBeginAtOddBlocksAndShareTheWork) {
  const Model& whole = bonded_packing();
  const Interactions& in = whole.interactions;
  const std::vector<uint32_t> starts = slab_starts(whole, 4);
  ASSERT_EQ(starts.size(), 3u);
  double total = static_cast<double>(in.pairs.size() + whole.particles.size());
  uint32_t before = 0;
  for (size_t r = 0; r <= starts.size(); ++r) {
    const uint32_t end = r < starts.size() ? starts[r] : in.block_begin.size() - 1;
    if (r < starts.size()) {
      EXPECT_EQ(starts[r] % 2, 1u);
    }
    const double work = (in.block_pairs[end] - in.block_pairs[before]) +
                        (in.block_begin[end] - in.block_begin[before]);
    // a layer of cells is a fourteenth of this box: a slab is a quarter give or take one
    const double layer = total / static_cast<double>(in.block_begin.size() - 1);
    EXPECT_NEAR(work, total / 4.0, 1.5 * layer) << "slab " << r;
    before = end;
  }
}

TEST(Slabs, WhatIsNotDecomposedYetIsRefusedInOneLine) {
  Model with_energy = bonded_packing();
  with_energy.energy.on = true;
  try {
    cut_slab(with_energy, 0, 2);
    FAIL() << "an energy budget was decomposed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("energy budget"), std::string::npos) << e.what();
  }
  const Model& whole = bonded_packing();
  const size_t layers = whole.interactions.block_begin.size() - 1;
  try {
    cut_slab(whole, 0, static_cast<int>(layers));
    FAIL() << "more slabs than the layers allow";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few for"), std::string::npos) << e.what();
  }
}
