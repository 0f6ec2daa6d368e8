#pragma once
// Strength envelopes fitted to peak shear strength against normal stress: Mohr–Coulomb,
// Patton, Barton. Stresses in Pa, angles in radians, least squares in shear stress.
#include <optional>
#include <vector>

namespace rj::post {

struct EnvelopePoint {
  double normal_stress_pa = 0;
  double shear_stress_pa = 0;
};

// Root mean square of the residuals (measured − fitted), Pa.
double rms(const std::vector<double>& residuals);

// τ = c + σn·tan φ.
struct MohrCoulombFit {
  double cohesion_pa = 0;
  double friction_angle = 0; // φ, rad
  std::vector<double> residuals_pa;
  double rms_pa = 0;
  double shear_stress(double normal_stress_pa) const;
};

// Throws std::invalid_argument when there are fewer than two points, fewer than two distinct
// normal stresses, or a non-finite value.
MohrCoulombFit fit_mohr_coulomb(const std::vector<EnvelopePoint>& points);

// τ = σn·tan(φb + i), through the origin.
struct PattonFit {
  double total_angle = 0;               // φb + i, rad
  std::optional<double> basic_friction; // φb when given, rad
  std::optional<double> asperity_angle; // i = total − φb when φb is given, rad
  std::vector<double> residuals_pa;
  double rms_pa = 0;
  double shear_stress(double normal_stress_pa) const;
};

// One parameter: needs one point with σn > 0. Throws std::invalid_argument otherwise.
PattonFit fit_patton(const std::vector<EnvelopePoint>& points,
                     std::optional<double> basic_friction = std::nullopt);

// Barton's angle φb + JRC·log10(JCS/σn), rad, and τ = σn·tan of it.
double barton_angle(double normal_stress_pa, double jrc, double jcs_pa, double basic_friction);
double barton_shear_stress(double normal_stress_pa, double jrc, double jcs_pa,
                           double basic_friction);

struct BartonFit {
  double jrc = 0;
  double jcs_pa = 0;
  double basic_friction = 0; // rad
  std::vector<double> residuals_pa;
  double rms_pa = 0;
  double shear_stress(double normal_stress_pa) const {
    return barton_shear_stress(normal_stress_pa, jrc, jcs_pa, basic_friction);
  }
};

// JRC back-calculated by least squares (Gauss–Newton from the mean of the per-point values).
// One parameter: needs one point with 0 < σn < JCS. Throws std::invalid_argument for no usable
// point, JCS or φb out of range, or when no JRC keeps every point's angle below 90°.
BartonFit fit_barton(const std::vector<EnvelopePoint>& points, double jcs_pa,
                     double basic_friction);

// Tse & Cruden (1979): JRC = 32.2 + 32.47·log10 Z2 (the correlation rj-import reports;
// Z2 from profiles sampled at 0.25–0.5 mm in the original work). Unclamped; NaN for Z2 <= 0.
double jrc_from_z2(double z2);

} // namespace rj::post
