#pragma once
// The porosities a packing may be asked for: one range for the packing, the material file and
// the tools, so that they cannot disagree.
#include <sstream>
#include <string>
#include <utility>

namespace rj {

// The target porosities (exclusive bounds) that pack_box, the material files' genesis.porosity
// and rj-specimen --porosity accept. The target only sets how many particles are drawn: the
// packing ends at its jamming porosity, about 0.36 for a radius ratio of 1.66
// (docs/specimen.md), and the box is scaled to fit. Measured (pack_box, 12 mm boxes, rmin
// 0.4 mm, the sample granite): targets from 0.21 to 0.40 all jam at the locked-in stress, at a
// core porosity of 0.359-0.367, in a box 10% larger than asked at 0.21 and within 0.5% of it at
// 0.40. From 0.44 too few particles are drawn to jam well (core porosity 0.376, 3.2 contacts
// per particle), and from 0.5 the settling runs out of steps unjammed, 5-10 times off the
// stress. Below 0.2 the box would grow further, and placing the particles at 0.75 of their
// radii would near the solid fraction where random sequential addition jams (about 0.38).
inline constexpr std::pair<double, double> kPorosityBounds{0.2, 0.4};

inline constexpr bool porosity_in_bounds(double porosity) {
  return porosity > kPorosityBounds.first && porosity < kPorosityBounds.second;
}

// The message for a porosity out of kPorosityBounds, after the name it was given by:
// "<name> must lie between 0.2 and 0.4, not <porosity>".
inline std::string porosity_bounds_message(const std::string& name, double porosity) {
  std::ostringstream msg;
  msg.precision(10); // a value just past a bound must not read as the bound
  msg << name << " must lie between " << kPorosityBounds.first << " and " << kPorosityBounds.second
      << ", not " << porosity;
  return msg.str();
}

} // namespace rj
