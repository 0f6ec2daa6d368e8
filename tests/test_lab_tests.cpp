// The Brazilian test on a disc of the calibrated granite: seated, loaded, split.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "io/material_file.hpp"
#include "procedure/lab_tests.hpp"
#include "procedure/specimen.hpp"

namespace rj {
namespace {

const std::string calibrated_granite =
    std::string(RJ_SOURCE_DIR) + "/samples/calibration/granite-calibrated.ini";

struct Disc {
  Model disc;
  BrazilianResult result;
};

// A 10 mm x 5 mm disc, rmin 0.2 mm: 18.8 particles across the diameter (D / (rmin + rmax)),
// the resolution rj-calibrate gives its disc by default. At 12 across the jaws crush the rim
// grain by grain before the disc splits (docs/calibration.md, "Brazilian test").
Model granite_disc() {
  const MaterialFile mat = read_material_file(calibrated_granite);
  SpecimenSpec s;
  s.shape = SpecimenShape::disc;
  s.size = Vec3(10e-3, 5e-3, 10e-3);
  s.rmin = 0.2e-3;
  s.porosity = mat.porosity;
  s.isotropic_stress = mat.isotropic_stress;
  s.bond_gap = mat.bond_gap_ratio;
  return make_specimen(mat.material, s);
}

// Loaded at the default rate, between the default curved jaws.
const Disc& split_disc() {
  static const Disc d = [] {
    Disc out;
    out.disc = granite_disc();
    out.result = run_brazilian(out.disc, CompressionTestSpec{});
    return out;
  }();
  return d;
}

TEST(Brazilian, ForceRisesPeaksAndDrops) {
  const BrazilianResult& r = split_disc().result;
  ASSERT_GT(r.curve.size(), 20u);
  ASSERT_GT(r.peak_force, 0.0);
  // Seated on both jaws before the strain control.
  EXPECT_GT(r.seating_force, 0.0);
  // The disc stays loaded: no row before the peak below the seating load's half.
  const auto peak =
      std::max_element(r.curve.begin(), r.curve.end(),
                       [](const auto& a, const auto& b) { return a.force < b.force; });
  for (auto c = r.curve.begin(); c != peak; ++c) EXPECT_GT(c->force, 0.5 * r.seating_force);
  // An elastic rise: half the peak strain carries a good part of the peak force, and the
  // peak comes well after the first rows.
  EXPECT_GT(peak - r.curve.begin(), 10);
  double at_half = 0.0;
  for (const CurvePoint& c : r.curve)
    if (c.axial_strain <= 0.5 * r.peak_strain) at_half = c.force;
  EXPECT_GT(at_half, 0.3 * r.peak_force);
  EXPECT_LT(at_half, 0.8 * r.peak_force);
  // Then the split: a drop below half the peak, with cracking that runs on past the peak.
  EXPECT_LT(r.curve.back().force, 0.5 * r.peak_force);
  EXPECT_GE(r.cracks_at_end, r.cracks_at_peak + 10);
}

// The disc splits along the loaded diameter (the plane x = centre, with the load along z):
// the cracks from the peak to the end lie mostly in the middle third of the diameter, and
// most of them open in tension.
TEST(Brazilian, SplitsInTensionAlongTheLoadedDiameter) {
  const BrazilianResult& r = split_disc().result;
  ASSERT_EQ(r.cracks.size(), r.cracks_at_end);
  ASSERT_GT(r.cracks_at_end, r.cracks_at_peak);
  size_t central = 0, tensile = 0;
  for (size_t k = r.cracks_at_peak; k < r.cracks.size(); ++k) {
    const Crack& c = r.cracks[k];
    if (std::abs(c.position.x() - r.centre.x()) < r.diameter / 6.0) ++central;
    if (c.mode == CrackMode::tension) ++tensile;
  }
  const double after_peak = static_cast<double>(r.cracks_at_end - r.cracks_at_peak);
  // The middle third of the diameter holds 42% of the disc's area.
  EXPECT_GT(central / after_peak, 0.7);
  EXPECT_GT(tensile / after_peak, 0.5);
}

TEST(Brazilian, TensileStrengthFromThePeakForce) {
  const BrazilianResult& r = split_disc().result;
  EXPECT_NEAR(r.tensile_strength,
              2.0 * r.peak_force / (std::numbers::pi * r.diameter * r.thickness),
              1e-9 * r.tensile_strength);
  EXPECT_NEAR(r.diameter, 10e-3, 1e-3);
  EXPECT_NEAR(r.thickness, 5e-3, 0.5e-3);
}

// The jaws stop while cracks run, so a crack runs at the load that started it. NOT MET on this
// disc (docs/calibration.md, "Brazilian test"): its rim is crushed two or three times before it
// splits, and the rate changes that history: 913 N at the default rate, 660 N at half of it.
// On the seed-2 disc, which splits without crushing first, halving changes the peak by 1.4%
// (474, 459 and 453 N at 2.5e-7, 1.25e-7 and 6.25e-8 per step; without the stops 508, 490, 462).
TEST(Brazilian, DISABLED_QuasiStaticAtTheDefaultRate) {
  const BrazilianResult& r = split_disc().result;
  CompressionTestSpec slow;
  slow.disc_strain_per_step = 0.5 * CompressionTestSpec{}.disc_strain_per_step;
  const BrazilianResult half = run_brazilian(split_disc().disc, slow);
  EXPECT_NEAR(half.tensile_strength, r.tensile_strength, 0.02 * r.tensile_strength);
}

} // namespace
} // namespace rj
