#include "post/envelope_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rj::post {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

void check_finite(const std::vector<EnvelopePoint>& points, const char* fit) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].normal_stress_pa) || !std::isfinite(points[i].shear_stress_pa))
      throw std::invalid_argument(std::string(fit) + " fit: point " + std::to_string(i + 1) +
                                  " is not finite");
}

template <class Model> void fill_residuals(const std::vector<EnvelopePoint>& points, Model& fit) {
  fit.residuals_pa.clear();
  for (const EnvelopePoint& p : points)
    fit.residuals_pa.push_back(p.shear_stress_pa - fit.shear_stress(p.normal_stress_pa));
  fit.rms_pa = rms(fit.residuals_pa);
}

} // namespace

double rms(const std::vector<double>& residuals) {
  if (residuals.empty()) return 0;
  double s = 0;
  for (double r : residuals) s += r * r;
  return std::sqrt(s / static_cast<double>(residuals.size()));
}

double MohrCoulombFit::shear_stress(double normal_stress_pa) const {
  return cohesion_pa + normal_stress_pa * std::tan(friction_angle);
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<EnvelopePoint>& points) {
  check_finite(points, "Mohr-Coulomb");
  if (points.size() < 2)
    throw std::invalid_argument("Mohr-Coulomb fit (c, phi) needs at least 2 runs, got " +
                                std::to_string(points.size()));
  // Centred sums: exact for a line, well conditioned at any stress magnitude.
  const double n = static_cast<double>(points.size());
  double mx = 0, my = 0;
  for (const EnvelopePoint& p : points) {
    mx += p.normal_stress_pa / n;
    my += p.shear_stress_pa / n;
  }
  double sxx = 0, sxy = 0;
  for (const EnvelopePoint& p : points) {
    sxx += (p.normal_stress_pa - mx) * (p.normal_stress_pa - mx);
    sxy += (p.normal_stress_pa - mx) * (p.shear_stress_pa - my);
  }
  if (!(sxx > 1e-24 * mx * mx))
    throw std::invalid_argument("Mohr-Coulomb fit (c, phi) needs runs at 2 or more different "
                                "normal stresses; all are at the same one");
  const double slope = sxy / sxx;
  MohrCoulombFit fit;
  fit.friction_angle = std::atan(slope);
  fit.cohesion_pa = my - slope * mx;
  fill_residuals(points, fit);
  return fit;
}

double PattonFit::shear_stress(double normal_stress_pa) const {
  return normal_stress_pa * std::tan(total_angle);
}

PattonFit fit_patton(const std::vector<EnvelopePoint>& points,
                     std::optional<double> basic_friction) {
  check_finite(points, "Patton");
  // Least squares in τ for τ = σn·t: t = Σστ / Σσ²; the angle is atan t.
  double sxy = 0, sxx = 0;
  for (const EnvelopePoint& p : points) {
    sxy += p.normal_stress_pa * p.shear_stress_pa;
    sxx += p.normal_stress_pa * p.normal_stress_pa;
  }
  if (points.empty() || !(sxx > 0))
    throw std::invalid_argument("Patton fit needs at least 1 run at a non-zero normal stress");
  if (basic_friction && !(*basic_friction >= 0 && *basic_friction < kHalfPi))
    throw std::invalid_argument("Patton fit: basic friction angle must lie in [0, 90) degrees");
  PattonFit fit;
  fit.total_angle = std::atan(sxy / sxx);
  if (basic_friction) {
    fit.basic_friction = basic_friction;
    fit.asperity_angle = fit.total_angle - *basic_friction;
  }
  fill_residuals(points, fit);
  return fit;
}

double barton_angle(double normal_stress_pa, double jrc, double jcs_pa, double basic_friction) {
  return basic_friction + jrc * std::log10(jcs_pa / normal_stress_pa) * (std::numbers::pi / 180);
}

double barton_shear_stress(double normal_stress_pa, double jrc, double jcs_pa,
                           double basic_friction) {
  return normal_stress_pa * std::tan(barton_angle(normal_stress_pa, jrc, jcs_pa, basic_friction));
}

BartonFit fit_barton(const std::vector<EnvelopePoint>& points, double jcs_pa,
                     double basic_friction) {
  check_finite(points, "Barton");
  if (!(jcs_pa > 0 && std::isfinite(jcs_pa)))
    throw std::invalid_argument("Barton fit: JCS must be positive");
  if (!(basic_friction >= 0 && basic_friction < kHalfPi))
    throw std::invalid_argument("Barton fit: basic friction angle must lie in [0, 90) degrees");
  // Points at σn >= JCS carry no information on JRC (log10(JCS/σn) <= 0 is outside Barton's
  // range); they still count in the residuals.
  std::vector<EnvelopePoint> usable;
  for (const EnvelopePoint& p : points)
    if (p.normal_stress_pa > 0 && p.normal_stress_pa < jcs_pa) usable.push_back(p);
  if (usable.empty())
    throw std::invalid_argument("Barton fit needs at least 1 run with 0 < normal stress < JCS");

  // In degrees of angle per unit JRC: a(σ) = log10(JCS/σ)·π/180; θ = φb + JRC·a.
  auto slope = [&](double s) { return std::log10(jcs_pa / s) * (std::numbers::pi / 180); };
  // Largest JRC keeping every usable point's angle below 90°.
  double jrc_max = std::numeric_limits<double>::infinity();
  for (const EnvelopePoint& p : usable)
    jrc_max = std::min(jrc_max, (kHalfPi - basic_friction) / slope(p.normal_stress_pa));
  // Start: mean of the per-point values, (atan(τ/σ) − φb)/a.
  double jrc = 0;
  for (const EnvelopePoint& p : usable)
    jrc += (std::atan(p.shear_stress_pa / p.normal_stress_pa) - basic_friction) /
           slope(p.normal_stress_pa) / static_cast<double>(usable.size());
  jrc = std::min(jrc, 0.999 * jrc_max);
  // Gauss–Newton on r_k = τ_k − σ_k tan(θ_k(JRC)), dr/dJRC = −σ_k sec²θ_k a_k; step halved
  // whenever it would not lower the sum of squares or would cross 90°.
  auto sum_sq = [&](double j) {
    double s = 0;
    for (const EnvelopePoint& p : usable) {
      const double r =
          p.shear_stress_pa - barton_shear_stress(p.normal_stress_pa, j, jcs_pa, basic_friction);
      s += r * r;
    }
    return s;
  };
  double current = sum_sq(jrc);
  for (int it = 0; it < 100; ++it) {
    double jtj = 0, jtr = 0;
    for (const EnvelopePoint& p : usable) {
      const double th = barton_angle(p.normal_stress_pa, jrc, jcs_pa, basic_friction);
      const double c = std::cos(th);
      const double d = p.normal_stress_pa * slope(p.normal_stress_pa) / (c * c);
      const double r = p.shear_stress_pa - p.normal_stress_pa * std::tan(th);
      jtj += d * d;
      jtr += d * r;
    }
    if (!(jtj > 0)) break;
    double step = jtr / jtj;
    bool improved = false;
    for (int h = 0; h < 60; ++h, step /= 2) {
      const double next = jrc + step;
      if (next >= jrc_max) continue;
      const double value = sum_sq(next);
      if (value <= current) {
        improved = std::abs(step) > 1e-12 * std::max(1.0, std::abs(jrc));
        jrc = next;
        current = value;
        break;
      }
    }
    if (!improved) break;
  }
  if (!std::isfinite(jrc))
    throw std::invalid_argument("Barton fit did not converge (angle reaches 90 degrees)");
  BartonFit fit;
  fit.jrc = jrc;
  fit.jcs_pa = jcs_pa;
  fit.basic_friction = basic_friction;
  fill_residuals(points, fit);
  return fit;
}

double jrc_from_z2(double z2) {
  if (!(z2 > 0)) return std::numeric_limits<double>::quiet_NaN();
  return 32.2 + 32.47 * std::log10(z2);
}

} // namespace rj::post
