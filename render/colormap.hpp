#pragma once
// Colour maps: a sequential map for scalar values (displacement, damage, ...) and categorical
// colours for labels (joint side, crack mode, contact state).
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "render/image.hpp"

namespace rj::render {

class Colormap {
public:
  // Control colours spread evenly over [0, 1], interpolated linearly in RGB. Needs at least two.
  explicit Colormap(std::vector<Rgb> stops);

  // Dark blue through teal and green to yellow, with luminance rising monotonically so that
  // the order of values survives greyscale printing and colour-blind viewing.
  static Colormap sequential();

  // t is clamped to [0, 1].
  Rgb at(double t) const;
  // Maps value from [lo, hi]; NaN gives nan_colour(). A zero-width range maps to the middle.
  Rgb map(double value, double lo, double hi) const;
  static Rgb nan_colour() { return {128, 128, 128}; }

private:
  std::vector<Rgb> stops_;
};

// Colour i of a fixed palette of well separated colours; repeats after categorical_count().
Rgb categorical(int i);
int categorical_count();

// Smallest and largest finite value; {0, 0} when there is none.
std::pair<double, double> finite_range(std::span<const double> values);

// One colour per value.
std::vector<Rgb> map_values(std::span<const double> values, const Colormap& map, double lo,
                            double hi);

} // namespace rj::render
