#pragma once
// Synthetic joint surfaces with known roughness, generated directly in the conditioned frame:
// centred on the origin, x along the shear, mean height zero.
#include <cstdint>

#include "surface/mesh.hpp"

namespace rj {

enum class SyntheticKind { planar, sawtooth, sinusoid, fractal };

// Throws std::invalid_argument listing the kinds on an unknown name.
SyntheticKind synthetic_kind_from_name(const std::string& name);

struct SyntheticSpec {
  SyntheticKind kind = SyntheticKind::planar;
  double length = 0.1, width = 0.1; // extent along x and y, m
  double resolution = 0.5e-3;       // mesh node spacing, m
  // sawtooth: asperity angle (rad) and wavelength (m). Symmetric: both flanks at ±angle, a
  // valley at x = −length/2. Asymmetric: a ratchet whose flank facing +x rises at `angle` over
  // the whole wavelength and whose back drops vertically.
  double angle = 0.0;
  double wavelength = 0.01;
  bool asymmetric = false;
  double amplitude = 0.0; // sinusoid: z = amplitude·sin(2π(x + length/2)/wavelength), m
  // fractal: self-affine, isotropic power spectrum ∝ q^−2(1+H), rescaled to rms height `rms`.
  double hurst = 0.8;
  double rms = 1e-3;
  uint64_t seed = 1;
};

// Ridges of the sawtooth and sinusoid run along y, so profiles across the shear are flat.
// Throws std::invalid_argument naming the bad parameter.
TriangleMesh make_synthetic_surface(const SyntheticSpec& spec);

} // namespace rj
