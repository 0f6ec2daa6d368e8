#include "surface/directional.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rj {
namespace {

// Sum of squared residuals of the model for exponent c.
double misfit(const std::vector<double>& fraction, double a0, double c) {
  const double n = static_cast<double>(fraction.size());
  double s = 0;
  for (size_t k = 1; k < fraction.size(); ++k) {
    const double model = a0 * std::pow(1.0 - static_cast<double>(k) / n, c);
    s += (fraction[k] - model) * (fraction[k] - model);
  }
  return s;
}

// The misfit is smooth in c but not always convex, so a log-spaced scan brackets the minimum
// before golden-section refines it.
double fit_exponent(const std::vector<double>& fraction, double a0) {
  constexpr double c_max = 1000;
  double best_c = 0, best = misfit(fraction, a0, 0);
  std::vector<double> grid{0};
  for (double c = 1e-3; c <= c_max; c *= 1.25) grid.push_back(c);
  size_t best_k = 0;
  for (size_t k = 1; k < grid.size(); ++k) {
    const double m = misfit(fraction, a0, grid[k]);
    if (m < best) best = m, best_k = k;
  }
  double lo = grid[best_k == 0 ? 0 : best_k - 1];
  double hi = grid[std::min(best_k + 1, grid.size() - 1)];
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c1 = hi - g * (hi - lo), c2 = lo + g * (hi - lo);
  double m1 = misfit(fraction, a0, c1), m2 = misfit(fraction, a0, c2);
  for (int it = 0; it < 100 && hi - lo > 1e-10 * (1 + hi); ++it) {
    if (m1 < m2) {
      hi = c2, c2 = c1, m2 = m1;
      c1 = hi - g * (hi - lo), m1 = misfit(fraction, a0, c1);
    } else {
      lo = c1, c1 = c2, m1 = m2;
      c2 = lo + g * (hi - lo), m2 = misfit(fraction, a0, c2);
    }
  }
  best_c = 0.5 * (lo + hi);
  if (misfit(fraction, a0, best_c) > best) best_c = grid[best_k];
  return best_c;
}

} // namespace

namespace {

// Per-triangle area vectors, computed once for all azimuths of a rose.
struct Facets {
  std::vector<Eigen::Vector3d> area_vector;
  std::vector<double> area;
  double total = 0;
  explicit Facets(const TriangleMesh& mesh) {
    const size_t n = mesh.triangle_count();
    area_vector.resize(n);
    area.resize(n);
    for (size_t t = 0; t < n; ++t) {
      area_vector[t] = mesh.area_vector(t);
      area[t] = area_vector[t].norm();
      total += area[t];
    }
  }
};

DirectionalRoughness directional(const Facets& f, double azimuth, int thresholds) {
  if (thresholds < 2) throw std::invalid_argument("directional roughness needs >= 2 thresholds");
  DirectionalRoughness r;
  r.azimuth = azimuth;
  const double tx = std::cos(azimuth), ty = std::sin(azimuth);
  const size_t n = f.area.size();
  std::vector<float> dip(n, 0.0f);
  double facing = 0;
  // Below this slope a triangle is level: rounding must not make a plane look rough.
  constexpr double level_slope = 1e-9;
  for (size_t t = 0; t < n; ++t) {
    const Eigen::Vector3d& av = f.area_vector[t];
    const double a = f.area[t];
    const double rise = -(av.x() * tx + av.y() * ty); // −(n·t)·|A|
    if (rise > level_slope * a && rise > level_slope * std::abs(av.z())) {
      const double theta = std::atan2(rise, av.z());
      dip[t] = static_cast<float>(theta);
      facing += a;
      r.theta_max = std::max(r.theta_max, theta);
    }
  }
  if (!(f.total > 0) || r.theta_max <= 0) return r;
  r.a0 = facing / f.total;
  std::vector<double> bins(static_cast<size_t>(thresholds), 0.0);
  for (size_t t = 0; t < n; ++t) {
    if (dip[t] <= 0) continue;
    auto b = static_cast<size_t>(std::floor(dip[t] / r.theta_max * thresholds));
    bins[std::min(b, bins.size() - 1)] += f.area[t];
  }
  std::vector<double> fraction(bins.size());
  double above = 0;
  for (size_t k = bins.size(); k-- > 0;) {
    above += bins[k];
    fraction[k] = above / f.total;
  }
  r.c = fit_exponent(fraction, r.a0);
  r.theta_max_over_c_plus_1 = r.theta_max / (r.c + 1);
  return r;
}

} // namespace

DirectionalRoughness directional_roughness(const TriangleMesh& mesh, double azimuth,
                                           int thresholds) {
  return directional(Facets(mesh), azimuth, thresholds);
}

std::vector<DirectionalRoughness> directional_roughness_rose(const TriangleMesh& mesh, double step,
                                                             int thresholds) {
  if (!(step > 0)) throw std::invalid_argument("directional roughness step must be positive");
  const Facets facets(mesh);
  const auto count = static_cast<long>(std::ceil(2 * std::numbers::pi / step - 1e-9));
  std::vector<DirectionalRoughness> rose(static_cast<size_t>(count));
#pragma omp parallel for schedule(dynamic)
  for (long k = 0; k < count; ++k)
    rose[static_cast<size_t>(k)] = directional(facets, static_cast<double>(k) * step, thresholds);
  return rose;
}

} // namespace rj
