// Envelope fits recover the parameters of synthetic envelopes: Patton, Barton, Mohr-Coulomb;
// Grasselli's criterion gives the values computed by hand; too few points and impossible
// inputs are refused with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "post/envelope_fit.hpp"
#include "post/grasselli.hpp"

using namespace rj::post;

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kMPa = 1e6;

std::vector<EnvelopePoint> sample(const std::vector<double>& sn, auto&& tau) {
  std::vector<EnvelopePoint> p;
  for (double s : sn) p.push_back({s, tau(s)});
  return p;
}

std::string message_of(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

} // namespace

TEST(PostEnvelope, PattonRecoversFortyDegrees) {
  const auto pts =
      sample({1 * kMPa, 5 * kMPa, 10 * kMPa}, [](double s) { return s * std::tan(40 * kDeg); });
  const PattonFit fit = fit_patton(pts);
  EXPECT_NEAR(fit.total_angle / kDeg, 40.0, 0.1);
  EXPECT_NEAR(fit.total_angle / kDeg, 40.0, 1e-9); // exact data: exact fit
  EXPECT_FALSE(fit.asperity_angle);
  EXPECT_LT(fit.rms_pa, 1e-6);
  ASSERT_EQ(fit.residuals_pa.size(), 3u);

  const PattonFit with_b = fit_patton(pts, 30 * kDeg);
  ASSERT_TRUE(with_b.asperity_angle);
  EXPECT_NEAR(*with_b.asperity_angle / kDeg, 10.0, 1e-9);
  EXPECT_NEAR(*with_b.basic_friction / kDeg, 30.0, 1e-12);
}

TEST(PostEnvelope, PattonIsLeastSquaresInShearStress) {
  // Two points off the line: tan of the fit is Σστ/Σσ², and the residuals are measured − fit.
  const std::vector<EnvelopePoint> pts = {{1e6, 1.0e6}, {2e6, 1.6e6}};
  const PattonFit fit = fit_patton(pts);
  const double t = (1e6 * 1e6 + 2e6 * 1.6e6) / (1e12 + 4e12);
  EXPECT_NEAR(std::tan(fit.total_angle), t, 1e-12);
  EXPECT_NEAR(fit.residuals_pa[0], 1e6 - 1e6 * t, 1e-6);
  EXPECT_NEAR(fit.rms_pa,
              std::sqrt((std::pow(1e6 - 1e6 * t, 2) + std::pow(1.6e6 - 2e6 * t, 2)) / 2), 1e-6);
}

TEST(PostEnvelope, BartonRecoversJrcTen) {
  const double jcs = 142.5 * kMPa, phib = 30 * kDeg;
  const auto pts = sample({1 * kMPa, 2 * kMPa, 5 * kMPa, 10 * kMPa},
                          [&](double s) { return barton_shear_stress(s, 10, jcs, phib); });
  const BartonFit fit = fit_barton(pts, jcs, phib);
  EXPECT_NEAR(fit.jrc, 10.0, 0.1);
  EXPECT_NEAR(fit.jrc, 10.0, 1e-6);
  EXPECT_LT(fit.rms_pa, 1.0);
  EXPECT_DOUBLE_EQ(fit.jcs_pa, jcs);
}

TEST(PostEnvelope, BartonFormula) {
  // φb 30°, JRC 10, JCS/σn = 100: angle 30 + 10·2 = 50°.
  EXPECT_NEAR(barton_angle(1e6, 10, 100e6, 30 * kDeg) / kDeg, 50.0, 1e-12);
  EXPECT_NEAR(barton_shear_stress(1e6, 10, 100e6, 30 * kDeg), 1e6 * std::tan(50 * kDeg), 1e-6);
}

TEST(PostEnvelope, BartonWithNoiseStaysClose) {
  const double jcs = 142.5 * kMPa, phib = 30 * kDeg;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<EnvelopePoint> pts;
  for (double s : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0})
    pts.push_back({s * kMPa, barton_shear_stress(s * kMPa, 14, jcs, phib) * (1 + noise(rng))});
  const BartonFit fit = fit_barton(pts, jcs, phib);
  EXPECT_NEAR(fit.jrc, 14.0, 0.3);
  // The fit is a least-squares minimum: moving JRC either way raises the residual.
  for (double d : {-0.01, 0.01}) {
    BartonFit other = fit;
    other.jrc += d;
    double s2 = 0;
    for (const EnvelopePoint& p : pts)
      s2 += std::pow(p.shear_stress_pa - other.shear_stress(p.normal_stress_pa), 2);
    EXPECT_GT(std::sqrt(s2 / pts.size()), fit.rms_pa);
  }
}

TEST(PostEnvelope, BartonRefusesPointsAboveJcs) {
  const std::vector<EnvelopePoint> pts = {{200e6, 150e6}};
  EXPECT_NE(message_of([&] { fit_barton(pts, 142.5e6, 30 * kDeg); }).find("< JCS"),
            std::string::npos);
  EXPECT_NE(message_of([&] { fit_barton(pts, -1, 30 * kDeg); }).find("JCS must be positive"),
            std::string::npos);
}

TEST(PostEnvelope, MohrCoulombRecoversLine) {
  const double c = 2.5 * kMPa, phi = 35 * kDeg;
  const auto pts = sample({1 * kMPa, 4 * kMPa, 9 * kMPa, 15 * kMPa},
                          [&](double s) { return c + s * std::tan(phi); });
  const MohrCoulombFit fit = fit_mohr_coulomb(pts);
  EXPECT_NEAR(fit.cohesion_pa, c, 1e-3);
  EXPECT_NEAR(fit.friction_angle / kDeg, 35.0, 1e-9);
  EXPECT_LT(fit.rms_pa, 1e-3);
  EXPECT_NEAR(fit.shear_stress(10 * kMPa), c + 10 * kMPa * std::tan(phi), 1e-3);
}

TEST(PostEnvelope, MohrCoulombResidualsOfScatteredPoints) {
  // Three points: (1, 1), (2, 3), (3, 2) MPa → slope 0.5, intercept 1 MPa; residuals −0.5, 1,
  // −0.5 MPa.
  const std::vector<EnvelopePoint> pts = {{1e6, 1e6}, {2e6, 3e6}, {3e6, 2e6}};
  const MohrCoulombFit fit = fit_mohr_coulomb(pts);
  EXPECT_NEAR(std::tan(fit.friction_angle), 0.5, 1e-12);
  EXPECT_NEAR(fit.cohesion_pa, 1e6, 1e-6);
  EXPECT_NEAR(fit.residuals_pa[1], 1e6, 1e-6);
  EXPECT_NEAR(fit.rms_pa, std::sqrt(1.5e12 / 3), 1e-6);
}

TEST(PostEnvelope, MohrCoulombNeedsTwoNormalStresses) {
  EXPECT_NE(message_of([] {
              fit_mohr_coulomb({{1e6, 1e6}});
            }).find("at least 2 runs, got 1"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              fit_mohr_coulomb({{1e6, 1e6}, {1e6, 1.1e6}});
            }).find("different normal stresses"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              fit_mohr_coulomb({{1e6, NAN}, {2e6, 1e6}});
            }).find("not finite"),
            std::string::npos);
}

TEST(PostEnvelope, PattonNeedsAPoint) {
  EXPECT_NE(message_of([] { fit_patton({}); }).find("at least 1 run"), std::string::npos);
}

TEST(PostEnvelope, JrcFromZ2IsTseCruden) {
  EXPECT_NEAR(jrc_from_z2(1.0), 32.2, 1e-12);
  EXPECT_NEAR(jrc_from_z2(0.1), 32.2 - 32.47, 1e-12);
  EXPECT_NEAR(jrc_from_z2(std::pow(10.0, (10 - 32.2) / 32.47)), 10.0, 1e-9);
  EXPECT_TRUE(std::isnan(jrc_from_z2(0.0)));
}

TEST(PostEnvelope, GrasselliAgainstHandValues) {
  // A0 0.5, θ*max 60°, C 5: θ = 10°, and 10^1.18 = 15.13561°, so φr 30° gives 45.13561°;
  // tan 45.13561° = 1.0047386; exp(−10·1/(9·0.5·10)) = exp(−0.22222) = 0.8007374.
  const GrasselliRoughness r{0.5, 60 * kDeg, 5};
  EXPECT_NEAR(r.parameter() / kDeg, 10.0, 1e-12);
  EXPECT_NEAR(grasselli_angle(r, 30 * kDeg) / kDeg, 45.13561248, 1e-7);
  EXPECT_NEAR(grasselli_shear_stress(1 * kMPa, r, 10 * kMPa, 30 * kDeg), 1.809281917e6, 1.0);
  // σn = σt: exp(−10/4.5) = 0.1083680, the asperities' share nearly gone.
  EXPECT_NEAR(grasselli_shear_stress(10 * kMPa, r, 10 * kMPa, 30 * kDeg), 11.13627239e6, 10.0);
  // Schistosity at 60° from the normal halves the exponent: θ = 40°/(3+1) = 10°, and
  // 10^0.59 = 3.890451°; with A0 0.45, σt 8 MPa, σn 5 MPa, φr 28°:
  // τ = 5·tan 31.890451°·(1 + exp(−10·5/(9·0.45·8))) = 3.775887 MPa.
  const GrasselliRoughness s{0.45, 40 * kDeg, 3};
  EXPECT_NEAR(grasselli_angle(s, 28 * kDeg, 60 * kDeg) / kDeg, 31.89045145, 1e-7);
  EXPECT_NEAR(grasselli_shear_stress(5 * kMPa, s, 8 * kMPa, 28 * kDeg, 60 * kDeg), 3.775887095e6,
              1.0);
  // No normal stress, no strength; at large σn/σt it tends to σn·tan(φr + θ^1.18).
  EXPECT_EQ(grasselli_shear_stress(0, r, 10 * kMPa, 30 * kDeg), 0.0);
  EXPECT_NEAR(grasselli_shear_stress(1e3 * kMPa, r, 10 * kMPa, 30 * kDeg),
              1e3 * kMPa * std::tan(45.13561248 * kDeg), 1e3);
}

TEST(PostEnvelope, GrasselliRefusesImpossibleInputs) {
  const GrasselliRoughness r{0.5, 60 * kDeg, 5};
  EXPECT_NE(message_of([&] { grasselli_shear_stress(1e6, r, 0, 30 * kDeg); }).find("tensile"),
            std::string::npos);
  EXPECT_NE(message_of([&] { grasselli_shear_stress(-1, r, 1e7, 30 * kDeg); }).find("normal"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              grasselli_shear_stress(1e6, {0, 60 * kDeg, 5}, 1e7, 0);
            }).find("A0"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              grasselli_shear_stress(1e6, {0.5, 60 * kDeg, -1}, 1e7, 0);
            }).find("C must"),
            std::string::npos);
  // θ = 60° with C = 0: 60^1.18 = 125° on top of φr reaches 90°.
  EXPECT_NE(message_of([&] {
              grasselli_shear_stress(1e6, {0.5, 60 * kDeg, 0}, 1e7, 0);
            }).find("reaches 90"),
            std::string::npos);
}
