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

// A 10 mm x 5 mm disc, rmin 0.3 mm (10 particles across the diameter).
const Disc& split_disc() {
  static const Disc d = [] {
    const MaterialFile mat = read_material_file(calibrated_granite);
    SpecimenSpec s;
    s.shape = SpecimenShape::disc;
    s.size = Vec3(10e-3, 5e-3, 10e-3);
    s.rmin = 0.3e-3;
    s.porosity = mat.porosity;
    s.isotropic_stress = mat.isotropic_stress;
    s.bond_gap = mat.bond_gap_ratio;
    Disc out;
    out.disc = make_specimen(mat.material, s);
    CompressionTestSpec fast; // four times the default rate, to keep the suite short
    fast.strain_per_step = 1e-6;
    out.result = run_brazilian(out.disc, fast);
    return out;
  }();
  return d;
}

// NOT MET with the granite recalibrated on the current genesis (docs/calibration.md,
// "Brazilian test"): at 12 grains across the platens crush the seed-1 disc's rim grain after
// grain (the force falls to zero seven times; first peak 343 N at 0.29% strain, the highest
// 1313 N at 3.1%), so the curve is not an elastic rise to one split. A 20 mm disc of the same
// grains (3437 particles) also cracks from 250 N on and peaks at 1342 N at 0.77%. The load
// needs to spread over an arc of the rim (curved jaws, or many more grains across).
TEST(Brazilian, DISABLED_ForceRisesPeaksAndDrops) {
  const BrazilianResult& r = split_disc().result;
  ASSERT_GT(r.curve.size(), 20u);
  ASSERT_GT(r.peak_force, 0.0);
  // Seated on both platens before the strain control.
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
  // Then a lasting drop.
  EXPECT_LT(r.curve.back().force, 0.7 * r.peak_force);
}

// NOT MET, for the same reason: 79 cracks before half the highest peak.
TEST(Brazilian, DISABLED_ElasticRiseThenCracking) {
  const BrazilianResult& r = split_disc().result;
  // No bond breaks while the force is below half its peak; cracking comes with the peak.
  size_t at_half = 0;
  for (const CurvePoint& c : r.curve) {
    if (c.force >= 0.5 * r.peak_force) break;
    at_half = c.tensile_cracks + c.shear_cracks;
  }
  EXPECT_LE(at_half, 2u);
  EXPECT_GT(r.cracks_at_peak, at_half);
  EXPECT_GE(r.cracks_at_end, r.cracks_at_peak + 10);
}

TEST(Brazilian, TensileStrengthFromThePeakForce) {
  const BrazilianResult& r = split_disc().result;
  EXPECT_NEAR(r.tensile_strength,
              2.0 * r.peak_force / (std::numbers::pi * r.diameter * r.thickness),
              1e-9 * r.tensile_strength);
  EXPECT_NEAR(r.diameter, 10e-3, 1e-3);
  EXPECT_NEAR(r.thickness, 5e-3, 0.5e-3);
}

// NOT MET YET (docs/calibration.md, "Brazilian test"): bonded-particle granite with equal bond
// tensile and shear strengths splits at a tenth to a quarter of its UCS (Potyondy & Cundall
// 2004), 14-36 MPa for the calibrated material's 142.5 MPa. With the earlier genesis this disc
// gave 6.6 MPa, the platens crushing one or two rim grains first; now 15.3 MPa, inside the
// range but from a rim flattened by that crushing, so it stays disabled until the load
// spreads over an arc of the rim.
TEST(Brazilian, DISABLED_TensileStrengthInThePfcRange) {
  const BrazilianResult& r = split_disc().result;
  EXPECT_GT(r.tensile_strength, 142.5e6 / 10.0);
  EXPECT_LT(r.tensile_strength, 142.5e6 / 4.0);
}

} // namespace
} // namespace rj
