#pragma once
// Profile roughness of a resampled joint surface: Z2 (Tse & Cruden 1979), JRC from Z2, Rq,
// and a Hurst exponent estimate from the power spectrum.
#include <cstddef>

#include "surface/height_field.hpp"

namespace rj {

struct ProfileRoughness {
  double z2_x = 0;       // mean over profiles parallel to x of Z2 = sqrt(Σ Δz² / (M Δx²))
  double z2_y = 0;       // same, profiles parallel to y
  size_t profiles_x = 0; // profiles with at least 2 intervals of surface
  size_t profiles_y = 0;
  double rq_m = 0; // rms height about the mean of the sampled nodes
};

// Only consecutive nodes that both lie on the surface form an interval, so holes and an
// irregular outline shorten profiles instead of biasing them.
ProfileRoughness profile_roughness(const HeightField& field);

struct JrcEstimate {
  double jrc = 0;        // 32.2 + 32.47 log10(Z2), clamped to [0, 20]
  double unclamped = 0;  // before clamping (−infinity for Z2 = 0)
  bool in_range = false; // whether the correlation was used inside its range 0–20
};
JrcEstimate jrc_from_z2(double z2);

// Hurst exponent H from the radially averaged 2-D power spectrum of the heights,
// C(q) ∝ q^−2(1+H), fitted in log-log over wavenumbers from 5% to 50% of Nyquist (below, too
// few modes; above, the grid's cut-off bends the spectrum). No window is applied: the estimate
// is exact in expectation for a periodic surface (the synthetic ones); the edges of a scan add
// leakage that pulls H towards 0.5. NaN when the field has holes or fewer than 64 nodes a side.
double hurst_exponent_psd(const HeightField& field);

} // namespace rj
