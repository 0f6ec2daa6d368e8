#include "post/grasselli.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rj::post {

namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

double grasselli_angle(const GrasselliRoughness& r, double residual_friction, double schistosity) {
  if (!(r.a0 > 0 && r.a0 <= 1)) throw std::invalid_argument("Grasselli: A0 must lie in (0, 1]");
  if (!(r.theta_max >= 0 && r.theta_max < std::numbers::pi / 2))
    throw std::invalid_argument("Grasselli: theta*max must lie in [0, 90) degrees");
  if (!(r.c >= 0 && std::isfinite(r.c)))
    throw std::invalid_argument("Grasselli: C must be finite and non-negative");
  if (!(residual_friction >= 0 && residual_friction < std::numbers::pi / 2))
    throw std::invalid_argument("Grasselli: the residual friction angle must lie in [0, 90)");
  if (!std::isfinite(schistosity))
    throw std::invalid_argument("Grasselli: the schistosity angle is not finite");
  const double theta_deg = r.parameter() / kDeg;
  const double angle = residual_friction + std::pow(theta_deg, 1.18 * std::cos(schistosity)) * kDeg;
  if (!(angle < std::numbers::pi / 2))
    throw std::invalid_argument("Grasselli: phi_r + theta^(1.18 cos alpha) reaches 90 degrees");
  return angle;
}

double grasselli_shear_stress(double normal_stress_pa, const GrasselliRoughness& r,
                              double tensile_strength_pa, double residual_friction,
                              double schistosity) {
  if (!(normal_stress_pa >= 0 && std::isfinite(normal_stress_pa)))
    throw std::invalid_argument("Grasselli: the normal stress must be finite and >= 0");
  if (!(tensile_strength_pa > 0 && std::isfinite(tensile_strength_pa)))
    throw std::invalid_argument("Grasselli: the tensile strength must be positive");
  const double angle = grasselli_angle(r, residual_friction, schistosity);
  const double theta_deg = r.parameter() / kDeg;
  // The exponential carries the asperities' share: 2·σn·tan at σn → 0, 1·σn·tan as σn/σt grows.
  const double asperities =
      1 + std::exp(-theta_deg * normal_stress_pa / (9 * r.a0 * tensile_strength_pa));
  return normal_stress_pa * std::tan(angle) * asperities;
}

} // namespace rj::post
