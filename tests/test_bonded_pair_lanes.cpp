// The four-lane bonded pair update (contact/bonded_pair_lanes.hpp) against the scalar models it
// restates: every output of every lane equals the scalar update's bit for bit, over pairs that
// touch and do not, slip and stick, hold and break in tension and in shear, with and without
// friction and a Coulomb bond, so that the solver can use either without changing a result.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "contact/bonded_pair_lanes.hpp"
#include "contact/kinematics.hpp"
#include "contact/linear_contact.hpp"
#include "contact/parallel_bond.hpp"
#include "solve/instruction_sets.hpp"

namespace rj {
namespace {

struct PairInput {
  Vec3 xi, vi, wi, xj, vj, wj;
  double ri, rj;
  Vec3 contact_shear;
  ParallelBond bond;
};

struct PairOutput {
  Vec3 normal, force, moment, contact_shear;
  double arm_i, arm_j;
  ParallelBond bond;
};

struct Setting {
  LinearContactProperties contact;
  ParallelBondProperties bond;
  double dt;
};

// What the solver's scalar pair update computes for an intact bonded pair.
PairOutput scalar_update(const PairInput& in, const Setting& s) {
  const ContactKinematics k =
      sphere_kinematics(in.xi, in.ri, in.vi, in.wi, in.xj, in.rj, in.vj, in.wj, s.dt);
  const double inv_rsum = 1.0 / (in.ri + in.rj);
  const double kn = s.contact.normal_stiffness_from(std::min(in.ri, in.rj), inv_rsum);
  LinearContact contact{in.contact_shear};
  Vec3 force =
      contact.update(k, kn, kn * (1.0 / s.contact.stiffness_ratio), s.contact.friction, s.dt);
  ParallelBond bond = in.bond;
  const BondSection section(s.bond, in.ri, in.rj, inv_rsum, 1.0 / s.bond.stiffness_ratio);
  const ParallelBond::Load load = bond.update(k, section, s.bond, s.dt);
  force += load.force;
  return {k.normal, force, load.moment, contact.shear_force, k.arm_i, k.arm_j, bond};
}

// The same four pairs through the lanes, in the solver's hot-loop clones.
RJ_HOT_LOOP void lane_update(const PairInput* in, const Setting& s, PairOutput* out) {
  using namespace lanes;
  BondedPairs p;
  for (int l = 0; l < width; ++l) {
    put(p.xi, l, in[l].xi), put(p.vi, l, in[l].vi), put(p.wi, l, in[l].wi), p.ri[l] = in[l].ri;
    put(p.xj, l, in[l].xj), put(p.vj, l, in[l].vj), put(p.wj, l, in[l].wj), p.rj[l] = in[l].rj;
    put(p.contact_shear, l, in[l].contact_shear);
    const ParallelBond& b = in[l].bond;
    p.bond.normal_force[l] = b.normal_force, p.bond.twist_moment[l] = b.twist_moment;
    put(p.bond.shear_force, l, b.shear_force), put(p.bond.bending_moment, l, b.bending_moment);
    p.bond.tensile_strength[l] = b.tensile_strength, p.bond.shear_strength[l] = b.shear_strength;
  }
  const BondedPairsStep step =
      advance(p, s.contact, 1.0 / s.contact.stiffness_ratio, s.bond, 1.0 / s.bond.stiffness_ratio,
              std::tan(s.bond.friction_angle), s.dt);
  for (int l = 0; l < width; ++l) {
    PairOutput& o = out[l];
    o.normal = get(step.k.normal, l), o.force = get(step.force, l);
    o.moment = get(step.load.moment, l), o.contact_shear = get(p.contact_shear, l);
    o.arm_i = step.k.arm_i[l], o.arm_j = step.k.arm_j[l];
    o.bond = in[l].bond;
    o.bond.normal_force = p.bond.normal_force[l], o.bond.twist_moment = p.bond.twist_moment[l];
    o.bond.shear_force = get(p.bond.shear_force, l);
    o.bond.bending_moment = get(p.bond.bending_moment, l);
    if (step.load.tension[l]) o.bond.broken = CrackMode::tension;
    if (step.load.shear[l]) o.bond.broken = CrackMode::shear;
  }
}

void expect_same_bits(double scalar, double lane, const char* what, int pair) {
  EXPECT_EQ(std::bit_cast<uint64_t>(scalar), std::bit_cast<uint64_t>(lane))
      << what << " of pair " << pair << ": scalar " << scalar << ", lane " << lane;
}
void expect_same_bits(const Vec3& scalar, const Vec3& lane, const char* what, int pair) {
  for (int d = 0; d < 3; ++d) expect_same_bits(scalar[d], lane[d], what, pair);
}

TEST(BondedPairLanes, EveryLaneRoundsAsTheScalarContactAndBondDo) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
  auto vec = [&](double scale) -> Vec3 { return Vec3(unit(rng), unit(rng), unit(rng)) * scale; };
  int breaks[3] = {0, 0, 0}, slips = 0, apart = 0, pairs = 0;
  for (int round = 0; round < 4000; ++round) {
    Setting s;
    s.dt = 2e-7 * (0.5 + share(rng));
    s.contact.modulus = 5e9 * (0.5 + share(rng));
    s.contact.stiffness_ratio = 1.0 + 2.0 * share(rng);
    s.contact.friction = round % 4 == 0 ? 0.0 : share(rng);
    s.bond.radius_multiplier = 0.5 + share(rng);
    s.bond.modulus = 5e9 * (0.5 + share(rng));
    s.bond.stiffness_ratio = 1.0 + 2.0 * share(rng);
    s.bond.coulomb = round % 3 == 0;
    s.bond.friction_angle = 0.6 * share(rng);
    PairInput in[lanes::width];
    for (PairInput& p : in) {
      p.ri = 1e-3 * (0.6 + share(rng)), p.rj = 1e-3 * (0.6 + share(rng));
      // Centre distances from 8% overlap to 4% apart.
      const Vec3 n = vec(1.0).normalized();
      p.xi = vec(1e-2);
      p.xj = p.xi + (p.ri + p.rj) * (0.92 + 0.12 * share(rng)) * n;
      p.vi = vec(0.5), p.vj = vec(0.5), p.wi = vec(500.0), p.wj = vec(500.0);
      p.contact_shear = vec(share(rng) < 0.5 ? 1.0 : 100.0);
      ParallelBond& b = p.bond;
      const double force = 50.0 * share(rng), moment = 0.02 * share(rng);
      b.normal_force = unit(rng) * force, b.twist_moment = unit(rng) * moment;
      b.shear_force = vec(force), b.bending_moment = vec(moment);
      // Strengths about those of the stresses drawn: some bonds hold, some break.
      b.tensile_strength = 1e8 * (share(rng) < 0.2 ? 0.01 : 1.0) * share(rng);
      b.shear_strength = 1e8 * (share(rng) < 0.2 ? 0.01 : 1.0) * share(rng);
    }
    PairOutput lane[lanes::width];
    lane_update(in, s, lane);
    for (int l = 0; l < lanes::width; ++l, ++pairs) {
      const PairOutput scalar = scalar_update(in[l], s);
      expect_same_bits(scalar.normal, lane[l].normal, "normal", pairs);
      expect_same_bits(scalar.force, lane[l].force, "force", pairs);
      expect_same_bits(scalar.moment, lane[l].moment, "moment", pairs);
      expect_same_bits(scalar.contact_shear, lane[l].contact_shear, "contact shear", pairs);
      expect_same_bits(scalar.arm_i, lane[l].arm_i, "arm i", pairs);
      expect_same_bits(scalar.arm_j, lane[l].arm_j, "arm j", pairs);
      expect_same_bits(scalar.bond.normal_force, lane[l].bond.normal_force, "bond Fn", pairs);
      expect_same_bits(scalar.bond.twist_moment, lane[l].bond.twist_moment, "bond Mt", pairs);
      expect_same_bits(scalar.bond.shear_force, lane[l].bond.shear_force, "bond Fs", pairs);
      expect_same_bits(scalar.bond.bending_moment, lane[l].bond.bending_moment, "bond Mb", pairs);
      EXPECT_EQ(scalar.bond.broken, lane[l].bond.broken) << "pair " << pairs;
      ++breaks[static_cast<int>(scalar.bond.broken)];
      const double overlap = in[l].ri + in[l].rj - (in[l].xj - in[l].xi).norm();
      const double fn = s.contact.normal_stiffness(in[l].ri, in[l].rj) * overlap;
      if (overlap <= 0.0)
        ++apart;
      else if (s.contact.friction > 0.0 &&
               std::abs(scalar.contact_shear.norm() - s.contact.friction * fn) <= 1e-9 * fn)
        ++slips; // held at the friction limit
    }
    if (HasFailure()) return;
  }
  // The cases the comparison is meant to cover all occurred.
  EXPECT_GT(breaks[static_cast<int>(CrackMode::none)], 1000);
  EXPECT_GT(breaks[static_cast<int>(CrackMode::tension)], 1000);
  EXPECT_GT(breaks[static_cast<int>(CrackMode::shear)], 1000);
  EXPECT_GT(apart, 1000);
  EXPECT_GT(slips, 1000);
}

} // namespace
} // namespace rj
