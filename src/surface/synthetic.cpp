#include "surface/synthetic.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "model/parameter_error.hpp"

namespace rj {
namespace {

constexpr double pi = std::numbers::pi;
constexpr size_t max_nodes = 20'000'000;

struct Station {
  double x, z;
};

size_t intervals(double span, double resolution) {
  return std::max<size_t>(1, static_cast<size_t>(std::llround(span / resolution)));
}

void check_positive(double v, const char* parameter, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw ParameterError(parameter,
                         std::string("synthetic surface: ") + what + " must be positive");
}

[[noreturn]] void too_fine() {
  throw ParameterError("resolution",
                       "synthetic surface: the resolution is too fine (over 20 million nodes)");
}

// Uniform stations over [-L/2, L/2] with the given kink positions inserted (a node within a
// millionth of a spacing of a kink is moved onto it, so flanks stay exactly planar).
std::vector<double> stations_with_kinks(double length, double resolution,
                                        std::vector<double> kinks) {
  const size_t n = intervals(length, resolution);
  const double dx = length / static_cast<double>(n);
  std::vector<double> xs;
  for (size_t i = 0; i <= n; ++i) xs.push_back(-length / 2 + dx * static_cast<double>(i));
  for (double k : kinks) {
    auto it = std::lower_bound(xs.begin(), xs.end(), k);
    if (it != xs.end() && std::abs(*it - k) < 1e-6 * dx)
      *it = k;
    else if (it != xs.begin() && std::abs(*(it - 1) - k) < 1e-6 * dx)
      *(it - 1) = k;
    else
      xs.insert(it, k);
  }
  return xs;
}

std::vector<Station> sawtooth_profile(const SyntheticSpec& s) {
  const double L = s.length, lambda = s.wavelength, slope = std::tan(s.angle);
  std::vector<Station> out;
  if (!s.asymmetric) {
    std::vector<double> kinks;
    for (long m = 1; m * lambda / 2 < L * (1 - 1e-12); ++m)
      kinks.push_back(-L / 2 + m * lambda / 2);
    const double h = slope * lambda / 2;
    for (double x : stations_with_kinks(L, s.resolution, kinks)) {
      const double u = (x + L / 2) / lambda;
      double f = u - std::floor(u);
      // A kink computed as x = −L/2 + m·λ/2 lands on f = 0 or 0.5 up to rounding.
      if (f > 1 - 1e-9) f = 0;
      out.push_back({x, f < 0.5 ? 2 * h * f : 2 * h * (1 - f)});
    }
    return out;
  }
  std::vector<double> kinks;
  for (long m = 1; m * lambda < L * (1 - 1e-12); ++m) kinks.push_back(-L / 2 + m * lambda);
  const double top = slope * lambda;
  size_t next_kink = 0;
  for (double x : stations_with_kinks(L, s.resolution, kinks)) {
    if (next_kink < kinks.size() && x == kinks[next_kink]) {
      out.push_back({x, top}); // end of the rising flank, then the vertical drop
      out.push_back({x, 0});
      ++next_kink;
      continue;
    }
    const double u = (x + L / 2) / lambda;
    double f = u - std::floor(u);
    if (x == L / 2 && f < 1e-9) f = 1; // the last flank ends on its crest
    out.push_back({x, top * f});
  }
  return out;
}

std::vector<Station> sinusoid_profile(const SyntheticSpec& s) {
  std::vector<Station> out;
  for (double x : stations_with_kinks(s.length, s.resolution, {}))
    out.push_back({x, s.amplitude * std::sin(2 * pi * (x + s.length / 2) / s.wavelength)});
  return out;
}

// Extrudes an (x, z) profile along y; subtracts the profile's mean height (trapezoid rule, so
// vertical steps weigh nothing).
TriangleMesh extrude(std::vector<Station> profile, const SyntheticSpec& s) {
  double integral = 0;
  for (size_t k = 0; k + 1 < profile.size(); ++k)
    integral += 0.5 * (profile[k].z + profile[k + 1].z) * (profile[k + 1].x - profile[k].x);
  const double mean = integral / s.length;
  for (auto& st : profile) st.z -= mean;
  const size_t ny = intervals(s.width, s.resolution) + 1;
  if (profile.size() * ny > max_nodes) too_fine();
  const double dy = s.width / static_cast<double>(ny - 1);
  TriangleMesh mesh;
  mesh.vertices.reserve(profile.size() * ny);
  for (const auto& st : profile)
    for (size_t j = 0; j < ny; ++j)
      mesh.vertices.emplace_back(st.x, -s.width / 2 + dy * static_cast<double>(j), st.z);
  const auto nyu = static_cast<uint32_t>(ny);
  for (uint32_t i = 0; i + 1 < profile.size(); ++i)
    for (uint32_t j = 0; j + 1 < nyu; ++j) {
      const uint32_t a = i * nyu + j, b = (i + 1) * nyu + j, c = b + 1, d = a + 1;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

// Box–Muller on mt19937_64, whose output the standard fixes, so a seed gives the same surface
// with any standard library.
struct Gaussian {
  std::mt19937_64 engine;
  explicit Gaussian(uint64_t seed) : engine(seed) {}
  double uniform() { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; }
  std::complex<double> complex_normal() {
    const double r = std::sqrt(-2 * std::log(uniform())), phi = 2 * pi * uniform();
    return {r * std::cos(phi), r * std::sin(phi)};
  }
};

TriangleMesh fractal(const SyntheticSpec& s) {
  if (!(s.hurst > 0 && s.hurst <= 1))
    throw ParameterError("hurst", "synthetic surface: the Hurst exponent must lie in (0, 1]");
  check_positive(s.rms, "rms", "the rms height");
  const size_t nx = intervals(s.length, s.resolution) + 1,
               ny = intervals(s.width, s.resolution) + 1;
  if (nx * ny > max_nodes) too_fine();
  const double dx = s.length / static_cast<double>(nx - 1),
               dy = s.width / static_cast<double>(ny - 1);
  // Random complex amplitudes with |q|^−(1+H); the real part of the inverse transform is a
  // Gaussian field of that spectrum, periodic over the grid.
  Gaussian gauss(s.seed);
  std::vector<std::complex<double>> spectrum(nx * ny);
  for (size_t j = 0; j < ny; ++j)
    for (size_t i = 0; i < nx; ++i) {
      const double kx = static_cast<double>(i <= nx / 2 ? long(i) : long(i) - long(nx));
      const double ky = static_cast<double>(j <= ny / 2 ? long(j) : long(j) - long(ny));
      const double qx = 2 * pi * kx / (static_cast<double>(nx) * dx);
      const double qy = 2 * pi * ky / (static_cast<double>(ny) * dy);
      const double q = std::hypot(qx, qy);
      const std::complex<double> g = gauss.complex_normal();
      spectrum[j * nx + i] = q > 0 ? g * std::pow(q, -(1 + s.hurst)) : 0.0;
    }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> line, out;
  for (size_t j = 0; j < ny; ++j) {
    line.assign(spectrum.begin() + long(j * nx), spectrum.begin() + long((j + 1) * nx));
    fft.inv(out, line);
    std::copy(out.begin(), out.end(), spectrum.begin() + long(j * nx));
  }
  line.resize(ny);
  for (size_t i = 0; i < nx; ++i) {
    for (size_t j = 0; j < ny; ++j) line[j] = spectrum[j * nx + i];
    fft.inv(out, line);
    for (size_t j = 0; j < ny; ++j) spectrum[j * nx + i] = out[j];
  }
  double mean = 0;
  for (const auto& v : spectrum) mean += v.real();
  mean /= static_cast<double>(spectrum.size());
  double ss = 0;
  for (const auto& v : spectrum) ss += (v.real() - mean) * (v.real() - mean);
  const double scale = s.rms / std::sqrt(ss / static_cast<double>(spectrum.size()));
  TriangleMesh mesh;
  mesh.vertices.reserve(nx * ny);
  for (size_t i = 0; i < nx; ++i)
    for (size_t j = 0; j < ny; ++j)
      mesh.vertices.emplace_back(-s.length / 2 + dx * static_cast<double>(i),
                                 -s.width / 2 + dy * static_cast<double>(j),
                                 (spectrum[j * nx + i].real() - mean) * scale);
  const auto nyu = static_cast<uint32_t>(ny);
  for (uint32_t i = 0; i + 1 < nx; ++i)
    for (uint32_t j = 0; j + 1 < nyu; ++j) {
      const uint32_t a = i * nyu + j, b = (i + 1) * nyu + j, c = b + 1, d = a + 1;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

} // namespace

SyntheticKind synthetic_kind_from_name(const std::string& name) {
  if (name == "planar") return SyntheticKind::planar;
  if (name == "sawtooth") return SyntheticKind::sawtooth;
  if (name == "sinusoid") return SyntheticKind::sinusoid;
  if (name == "fractal") return SyntheticKind::fractal;
  throw ParameterError("kind", "unknown synthetic surface '" + name +
                                   "' (expected planar, sawtooth, sinusoid or fractal)");
}

TriangleMesh make_synthetic_surface(const SyntheticSpec& s) {
  check_positive(s.length, "length", "the length");
  check_positive(s.width, "width", "the width");
  check_positive(s.resolution, "resolution", "the resolution");
  if (s.resolution > std::min(s.length, s.width) / 2)
    throw ParameterError("resolution",
                         "synthetic surface: the resolution must be at most half the size");
  switch (s.kind) {
  case SyntheticKind::planar:
    return extrude(sinusoid_profile({.length = s.length,
                                     .width = s.width,
                                     .resolution = s.resolution,
                                     .wavelength = 1,
                                     .amplitude = 0}),
                   s);
  case SyntheticKind::sawtooth:
    check_positive(s.wavelength, "wavelength", "the wavelength");
    if (!(s.angle >= 0 && s.angle < pi / 2))
      throw ParameterError("angle", "synthetic surface: the asperity angle must lie in [0, 90) "
                                    "degrees");
    if (s.wavelength / (s.asymmetric ? 1 : 2) < s.resolution * (1 - 1e-9) && s.angle > 0)
      throw ParameterError("resolution", "synthetic surface: a flank is shorter than the "
                                         "resolution: refine it, or lengthen the wavelength");
    return extrude(sawtooth_profile(s), s);
  case SyntheticKind::sinusoid:
    check_positive(s.wavelength, "wavelength", "the wavelength");
    if (!(s.amplitude >= 0) || !std::isfinite(s.amplitude))
      throw ParameterError("amplitude", "synthetic surface: the amplitude must not be negative");
    return extrude(sinusoid_profile(s), s);
  case SyntheticKind::fractal:
    return fractal(s);
  }
  throw std::invalid_argument("synthetic surface: unknown kind");
}

} // namespace rj
