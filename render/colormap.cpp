#include "render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rj::render {

Colormap::Colormap(std::vector<Rgb> stops) : stops_(std::move(stops)) {
  if (stops_.size() < 2) throw std::invalid_argument("a colour map needs at least two colours");
}

Colormap Colormap::sequential() {
  return Colormap({{48, 18, 90}, {40, 80, 160}, {30, 150, 140}, {120, 200, 70}, {250, 230, 40}});
}

Rgb Colormap::at(double t) const {
  if (!(t >= 0.0)) t = 0.0; // also catches NaN
  if (t > 1.0) t = 1.0;
  const double s = t * static_cast<double>(stops_.size() - 1);
  const size_t i = std::min(static_cast<size_t>(s), stops_.size() - 2);
  const double f = s - static_cast<double>(i);
  auto mix = [f](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::lround(a + (static_cast<double>(b) - a) * f));
  };
  const Rgb& a = stops_[i];
  const Rgb& b = stops_[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgb Colormap::map(double value, double lo, double hi) const {
  if (std::isnan(value)) return nan_colour();
  if (!(hi > lo)) return at(0.5);
  return at((value - lo) / (hi - lo));
}

namespace {
// Hues spaced around the wheel, alternating lightness so neighbours differ in two ways.
constexpr std::array<Rgb, 8> kPalette = {{{66, 125, 200},
                                          {225, 125, 45},
                                          {85, 170, 85},
                                          {205, 60, 75},
                                          {150, 110, 195},
                                          {140, 95, 70},
                                          {215, 130, 185},
                                          {135, 135, 135}}};
} // namespace

Rgb categorical(int i) {
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<size_t>(((i % n) + n) % n)];
}

int categorical_count() {
  return static_cast<int>(kPalette.size());
}

std::pair<double, double> finite_range(std::span<const double> values) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) return {0.0, 0.0};
  return {lo, hi};
}

std::vector<Rgb> map_values(std::span<const double> values, const Colormap& map, double lo,
                            double hi) {
  std::vector<Rgb> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(map.map(v, lo, hi));
  return out;
}

} // namespace rj::render
