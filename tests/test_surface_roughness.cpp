// Roughness of synthetic surfaces against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "surface/directional.hpp"
#include "surface/height_field.hpp"
#include "surface/locator.hpp"
#include "surface/roughness.hpp"
#include "surface/surface_job.hpp"
#include "surface/synthetic.hpp"

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180;
constexpr double mm = 1e-3;

rj::SyntheticSpec sawtooth(double angle, bool asymmetric = false) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = 40 * mm;
  s.width = 20 * mm;
  s.resolution = 0.5 * mm;
  s.angle = angle;
  s.wavelength = 10 * mm;
  s.asymmetric = asymmetric;
  return s;
}

const rj::DirectionalRoughness& at_azimuth(const rj::SurfaceMetrics& m, double azimuth) {
  for (const auto& d : m.directional)
    if (std::abs(d.azimuth - azimuth) < 1e-9) return d;
  throw std::runtime_error("azimuth not in the rose");
}

TEST(SurfaceRoughness, PlanarHasNoRoughness) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::planar;
  s.length = 30 * mm;
  s.width = 20 * mm;
  s.resolution = 1 * mm;
  const rj::TriangleMesh mesh = rj::make_synthetic_surface(s);
  const rj::SurfaceMetrics m = rj::measure_surface(mesh, 0.5 * mm, 15 * deg);
  EXPECT_EQ(m.profiles.z2_x, 0.0);
  EXPECT_EQ(m.profiles.z2_y, 0.0);
  EXPECT_EQ(m.profiles.rq_m, 0.0);
  EXPECT_NEAR(m.area_m2, 30 * mm * 20 * mm, 1e-15);
  EXPECT_EQ(m.jrc_x.jrc, 0.0);
  EXPECT_FALSE(m.jrc_x.in_range); // log10(0): outside Tse & Cruden's range
  ASSERT_EQ(m.directional.size(), 24u);
  for (const auto& d : m.directional) {
    EXPECT_EQ(d.theta_max, 0.0);
    EXPECT_EQ(d.a0, 0.0);
  }
}

TEST(SurfaceRoughness, SymmetricSawtoothZ2IsTanIAlongShearAndZeroAcross) {
  for (double i : {10 * deg, 20 * deg, 35 * deg}) {
    const rj::TriangleMesh mesh = rj::make_synthetic_surface(sawtooth(i));
    // Sampling 0.5 mm puts nodes on every crest and valley (half wavelength 5 mm).
    const rj::SurfaceMetrics m = rj::measure_surface(mesh, 0.5 * mm, 15 * deg);
    EXPECT_NEAR(m.profiles.z2_x, std::tan(i), 1e-12) << i / deg;
    EXPECT_NEAR(m.profiles.z2_y, 0.0, 1e-12);
    EXPECT_NEAR(m.jrc_x.unclamped, 32.2 + 32.47 * std::log10(std::tan(i)), 1e-9);
    EXPECT_EQ(m.jrc_x.in_range, m.jrc_x.unclamped >= 0 && m.jrc_x.unclamped <= 20);
    // Flanks are planes: the true area is the plan area over cos i.
    EXPECT_NEAR(m.area_m2, 40 * mm * 20 * mm / std::cos(i), 1e-12);
    // Triangle wave of height h = tan i·λ/2, mean removed: Rq = h/√12 over whole periods,
    // sampled at 161 nodes (crest and valley values known): compare with the node average.
    const double h = std::tan(i) * 5 * mm;
    double ss = 0, sum = 0;
    for (int k = 0; k <= 80; ++k) {
      const double f = std::fmod(k * 0.5, 10.0) / 10.0;
      const double z = f < 0.5 ? 2 * h * f : 2 * h * (1 - f);
      sum += z;
      ss += z * z;
    }
    const double mean = sum / 81;
    EXPECT_NEAR(m.profiles.rq_m, std::sqrt(ss / 81 - mean * mean), 1e-12);

    // Tatone–Grasselli: half the area faces the shear, all at θ* = i.
    const auto& along = at_azimuth(m, 0);
    EXPECT_NEAR(along.theta_max, i, 1e-12);
    EXPECT_NEAR(along.a0, 0.5, 1e-12);
    EXPECT_NEAR(along.c, 0.0, 1e-9);
    EXPECT_NEAR(along.theta_max_over_c_plus_1, i, 1e-9);
    const auto& back = at_azimuth(m, pi);
    EXPECT_NEAR(back.theta_max, i, 1e-12);
    EXPECT_NEAR(back.a0, 0.5, 1e-12);
    // Across the ridges nothing faces the shear.
    EXPECT_EQ(at_azimuth(m, pi / 2).theta_max, 0.0);
    // Oblique: tan θ* = tan i · cos α.
    EXPECT_NEAR(at_azimuth(m, pi / 4).theta_max, std::atan(std::tan(i) * std::cos(pi / 4)), 1e-12);
    EXPECT_NEAR(at_azimuth(m, pi / 3).theta_max, std::atan(std::tan(i) * std::cos(pi / 3)), 1e-12);
  }
}

TEST(SurfaceRoughness, AsymmetricSawtoothFacesTheShearOnOneSide) {
  const double i = 25 * deg, lambda = 10 * mm, dx = 0.5 * mm;
  const rj::TriangleMesh mesh = rj::make_synthetic_surface(sawtooth(i, true));
  const rj::SurfaceMetrics m = rj::measure_surface(mesh, dx, 15 * deg);
  // 4 ramps of length λ/cos i and 3 vertical drops of height λ tan i (the last ramp ends on
  // its crest at the edge).
  const double ramps = 4 * lambda / std::cos(i), drops = 3 * lambda * std::tan(i);
  EXPECT_NEAR(m.area_m2, 20 * mm * (ramps + drops), 1e-12);
  const auto& along = at_azimuth(m, 0);
  EXPECT_NEAR(along.theta_max, i, 1e-12);
  EXPECT_NEAR(along.a0, ramps / (ramps + drops), 1e-12);
  EXPECT_NEAR(along.c, 0.0, 1e-9);
  const auto& back = at_azimuth(m, pi);
  EXPECT_NEAR(back.theta_max, pi / 2, 1e-12); // the vertical backs face a reversed shear
  EXPECT_NEAR(back.a0, drops / (ramps + drops), 1e-12);
  // Profiles along x: 80 intervals; at each of the 3 drops the sampled upper envelope takes the
  // crest at the drop's node, so one interval there falls by tan i·(λ − Δx) instead of rising by
  // tan i·Δx.
  const double n = 80, k = 3;
  EXPECT_NEAR(m.profiles.z2_x,
              std::tan(i) * std::sqrt(((n - k) * dx * dx + k * (lambda - dx) * (lambda - dx)) /
                                      (n * dx * dx)),
              1e-12);
}

TEST(SurfaceRoughness, SinusoidZ2IsItsRmsSlope) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sinusoid;
  s.length = 40 * mm;
  s.width = 10 * mm;
  s.resolution = 0.25 * mm;
  s.amplitude = 1 * mm;
  s.wavelength = 10 * mm;
  const double dx = 0.25 * mm, q = 2 * pi / s.wavelength, a = s.amplitude;
  const rj::SurfaceMetrics m = rj::measure_surface(rj::make_synthetic_surface(s), dx, 15 * deg);
  // Finite differences of a sine over whole periods: Z2 = √2 a sin(qΔx/2)/Δx exactly...
  EXPECT_NEAR(m.profiles.z2_x, std::sqrt(2.0) * a * std::sin(q * dx / 2) / dx, 1e-12);
  // ...which is the analytic rms slope a q/√2 to within (qΔx)²/24 = 0.1%.
  EXPECT_NEAR(m.profiles.z2_x / (a * q / std::sqrt(2.0)), 1.0, (q * dx) * (q * dx) / 24 * 1.01);
  EXPECT_NEAR(m.profiles.z2_y, 0.0, 1e-12);
  // 161 nodes over 4 periods, both ends at zero: Σ sin² = 80.
  EXPECT_NEAR(m.profiles.rq_m, a * std::sqrt(80.0 / 161.0), 1e-12);
  // Steepest facing slope of the interpolating mesh: the chord at the sine's zero crossing.
  EXPECT_NEAR(at_azimuth(m, 0).theta_max, std::atan(a * std::sin(q * dx) / dx), 1e-12);
}

TEST(SurfaceRoughness, JrcClampsAndFlags) {
  EXPECT_NEAR(rj::jrc_from_z2(0.2).jrc, 32.2 + 32.47 * std::log10(0.2), 1e-12);
  EXPECT_TRUE(rj::jrc_from_z2(0.2).in_range);
  EXPECT_EQ(rj::jrc_from_z2(0.01).jrc, 0.0);
  EXPECT_FALSE(rj::jrc_from_z2(0.01).in_range);
  EXPECT_EQ(rj::jrc_from_z2(1.0).jrc, 20.0);
  EXPECT_FALSE(rj::jrc_from_z2(1.0).in_range);
}

TEST(SurfaceRoughness, DirectionalFitRecoversAKnownExponent) {
  // A ridge profile of n facets of equal true area (segment L0·(cos θ, sin θ)) with dips
  // θ_k = θmax (1 − sqrt(k/n)): the area fraction steeper than θ is (1 − θ/θmax)² to within
  // 1/n, so the fit must give C = 2, A0 = 1 (every facet rises along +x).
  const double theta_max = 30 * deg, l0 = 1e-4;
  const int n = 1000;
  rj::TriangleMesh mesh;
  double x = 0, z = 0;
  for (int k = 0; k <= n; ++k) {
    mesh.vertices.emplace_back(x, 0, z);
    mesh.vertices.emplace_back(x, 1e-3, z);
    const double theta = theta_max * (1 - std::sqrt(static_cast<double>(k) / n));
    x += l0 * std::cos(theta);
    z += l0 * std::sin(theta);
  }
  for (uint32_t k = 0; k < static_cast<uint32_t>(n); ++k) {
    const uint32_t a = 2 * k, b = 2 * k + 2, c = 2 * k + 3, d = 2 * k + 1;
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
  }
  const rj::DirectionalRoughness r = rj::directional_roughness(mesh, 0, 100);
  EXPECT_NEAR(r.a0, 1.0, 1e-12);
  EXPECT_NEAR(r.theta_max, theta_max, 1e-12);
  EXPECT_NEAR(r.c, 2.0, 0.02);
  EXPECT_NEAR(r.theta_max_over_c_plus_1, r.theta_max / (r.c + 1), 1e-15);
  // Reversed shear: nothing rises.
  EXPECT_EQ(rj::directional_roughness(mesh, pi, 100).theta_max, 0.0);
}

TEST(SurfaceRoughness, FractalHasTheRequestedHurstExponentAndRms) {
  for (double hurst : {0.5, 0.8}) {
    rj::SyntheticSpec s;
    s.kind = rj::SyntheticKind::fractal;
    s.length = s.width = 25.5 * mm; // 256 nodes a side
    s.resolution = 0.1 * mm;
    s.hurst = hurst;
    s.rms = 0.4 * mm;
    s.seed = 7;
    const rj::TriangleMesh mesh = rj::make_synthetic_surface(s);
    const rj::SurfaceLocator where(mesh);
    const rj::HeightField field = rj::resample_height_field(where, s.resolution);
    ASSERT_EQ(field.nx, 256u);
    const rj::ProfileRoughness p = rj::profile_roughness(field);
    EXPECT_NEAR(p.rq_m, s.rms, 1e-12);
    // One realisation: the periodogram's scatter over the fitted band is about ±0.015.
    EXPECT_NEAR(rj::hurst_exponent_psd(field), hurst, 0.03) << "H = " << hurst;
  }
}

TEST(SurfaceRoughness, FractalIsReproducibleFromItsSeed) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::fractal;
  s.length = s.width = 10 * mm;
  s.resolution = 0.5 * mm;
  s.seed = 3;
  const auto a = rj::make_synthetic_surface(s), b = rj::make_synthetic_surface(s);
  s.seed = 4;
  const auto c = rj::make_synthetic_surface(s);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  double diff_same = 0, diff_other = 0;
  for (size_t k = 0; k < a.vertices.size(); ++k) {
    diff_same = std::max(diff_same, std::abs(a.vertices[k].z() - b.vertices[k].z()));
    diff_other = std::max(diff_other, std::abs(a.vertices[k].z() - c.vertices[k].z()));
  }
  EXPECT_EQ(diff_same, 0.0);
  EXPECT_GT(diff_other, 1e-5);
}

TEST(SurfaceRoughness, SyntheticRejectsBadParameters) {
  rj::SyntheticSpec s = sawtooth(95 * deg);
  EXPECT_THROW(rj::make_synthetic_surface(s), std::invalid_argument);
  s = sawtooth(20 * deg);
  s.resolution = -1;
  EXPECT_THROW(rj::make_synthetic_surface(s), std::invalid_argument);
  s = sawtooth(20 * deg);
  s.kind = rj::SyntheticKind::fractal;
  s.hurst = 1.5;
  EXPECT_THROW(rj::make_synthetic_surface(s), std::invalid_argument);
  EXPECT_THROW(rj::synthetic_kind_from_name("bumpy"), std::invalid_argument);
}

} // namespace
