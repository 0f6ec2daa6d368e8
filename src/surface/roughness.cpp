#include "surface/roughness.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace rj {
namespace {

// Z2 of the profile of n nodes starting at z[first], stride apart; NaN if under 2 intervals.
double profile_z2(const std::vector<double>& z, size_t first, size_t stride, size_t n, double dx) {
  double sum = 0;
  size_t intervals = 0;
  for (size_t k = 0; k + 1 < n; ++k) {
    const double a = z[first + k * stride], b = z[first + (k + 1) * stride];
    if (std::isfinite(a) && std::isfinite(b)) {
      sum += (b - a) * (b - a);
      ++intervals;
    }
  }
  if (intervals < 2) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(sum / (static_cast<double>(intervals) * dx * dx));
}

} // namespace

ProfileRoughness profile_roughness(const HeightField& f) {
  ProfileRoughness r;
  double sum_x = 0, sum_y = 0;
  for (size_t j = 0; j < f.ny; ++j) {
    const double z2 = profile_z2(f.z, j * f.nx, 1, f.nx, f.spacing);
    if (std::isfinite(z2)) {
      sum_x += z2;
      ++r.profiles_x;
    }
  }
  for (size_t i = 0; i < f.nx; ++i) {
    const double z2 = profile_z2(f.z, i, f.nx, f.ny, f.spacing);
    if (std::isfinite(z2)) {
      sum_y += z2;
      ++r.profiles_y;
    }
  }
  r.z2_x = r.profiles_x ? sum_x / static_cast<double>(r.profiles_x) : 0;
  r.z2_y = r.profiles_y ? sum_y / static_cast<double>(r.profiles_y) : 0;
  double mean = 0;
  size_t n = 0;
  for (double v : f.z)
    if (std::isfinite(v)) {
      mean += v;
      ++n;
    }
  if (n) {
    mean /= static_cast<double>(n);
    double ss = 0;
    for (double v : f.z)
      if (std::isfinite(v)) ss += (v - mean) * (v - mean);
    r.rq_m = std::sqrt(ss / static_cast<double>(n));
  }
  return r;
}

JrcEstimate jrc_from_z2(double z2) {
  JrcEstimate e;
  e.unclamped = z2 > 0 ? 32.2 + 32.47 * std::log10(z2) : -std::numeric_limits<double>::infinity();
  e.in_range = e.unclamped >= 0 && e.unclamped <= 20;
  e.jrc = std::clamp(e.unclamped, 0.0, 20.0);
  return e;
}

double hurst_exponent_psd(const HeightField& f) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (f.nx < 64 || f.ny < 64) return nan;
  std::vector<std::complex<double>> a(f.z.size());
  for (size_t k = 0; k < f.z.size(); ++k) {
    if (!std::isfinite(f.z[k])) return nan;
    a[k] = f.z[k];
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> line, out;
  for (size_t j = 0; j < f.ny; ++j) {
    line.assign(a.begin() + long(j * f.nx), a.begin() + long((j + 1) * f.nx));
    fft.fwd(out, line);
    std::copy(out.begin(), out.end(), a.begin() + long(j * f.nx));
  }
  line.resize(f.ny);
  for (size_t i = 0; i < f.nx; ++i) {
    for (size_t j = 0; j < f.ny; ++j) line[j] = a[j * f.nx + i];
    fft.fwd(out, line);
    for (size_t j = 0; j < f.ny; ++j) a[j * f.nx + i] = out[j];
  }
  // Log-spaced radial bins; the mean of log power per bin (its bias is a constant offset for
  // exponentially distributed periodogram values, so the slope is unaffected).
  const double nyquist = std::numbers::pi / f.spacing;
  const double lo = 0.05 * nyquist, hi = 0.5 * nyquist;
  constexpr int bins = 20;
  std::vector<double> log_q(bins, 0), log_p(bins, 0), count(bins, 0);
  const double lx = static_cast<double>(f.nx) * f.spacing,
               ly = static_cast<double>(f.ny) * f.spacing;
  for (size_t j = 0; j < f.ny; ++j)
    for (size_t i = 0; i < f.nx; ++i) {
      const double kx = i <= f.nx / 2 ? double(i) : double(i) - double(f.nx);
      const double ky = j <= f.ny / 2 ? double(j) : double(j) - double(f.ny);
      const double q = 2 * std::numbers::pi * std::hypot(kx / lx, ky / ly);
      const double power = std::norm(a[j * f.nx + i]);
      if (q < lo || q > hi || !(power > 0)) continue;
      const int b =
          std::min(bins - 1, static_cast<int>(std::log(q / lo) / std::log(hi / lo) * bins));
      log_q[b] += std::log(q);
      log_p[b] += std::log(power);
      count[b] += 1;
    }
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    const double x = log_q[b] / count[b], y = log_p[b] / count[b];
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  if (n < 3) return nan;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return -slope / 2 - 1;
}

} // namespace rj
