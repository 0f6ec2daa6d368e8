#pragma once
// Grasselli & Egger's (2003) peak shear strength of a rough joint, from its three-dimensional
// roughness along the shear (Tatone & Grasselli's A0, θ*max and C, surface/directional.hpp):
//
//   τp = σn · tan(φr + θ^(1.18·cos α)) · (1 + exp(−θ·σn / (9·A0·σt))),   θ = θ*max / (C + 1)
//
// θ in degrees (the exponent 1.18 was fitted in degrees, so the angle term is in degrees too),
// φr the residual friction angle, σt the intact rock's tensile strength, α the angle between
// the schistosity and the joint's normal (0 for an isotropic rock). The 2003 paper writes
// θ*max/C; the roughness parameter θ*max/(C+1) of Tatone & Grasselli (2009) replaces it here
// because it is the area under the fitted A(θ*)/A0 curve, which stays finite as C → 0 (a
// surface whose facing area hardly falls with dip), where θ*max/C does not.
namespace rj::post {

struct GrasselliRoughness {
  double a0 = 0;        // area fraction facing the shear, 0 < A0 <= 1
  double theta_max = 0; // θ*max, rad
  double c = 0;         // fitted exponent, >= 0
  double parameter() const { return theta_max / (c + 1); } // θ*max/(C+1), rad
};

// φr + θ^(1.18·cos α), rad. Throws std::invalid_argument for a roughness or angle out of range.
double grasselli_angle(const GrasselliRoughness& roughness, double residual_friction,
                       double schistosity = 0);

// τp, Pa. Throws std::invalid_argument for σn < 0, σt <= 0, a roughness out of range, or a
// friction angle that reaches 90°.
double grasselli_shear_stress(double normal_stress_pa, const GrasselliRoughness& roughness,
                              double tensile_strength_pa, double residual_friction,
                              double schistosity = 0);

} // namespace rj::post
