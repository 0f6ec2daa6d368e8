#pragma once
// Quantities typed by the user ("5MPa", "2mm", "30deg") converted to SI.
#include <string>
#include <string_view>
#include <vector>

namespace rj {

enum class Dimension {
  dimensionless, // plain number, or "%" (divided by 100)
  length,        // m; mm, cm, um, km
  stress,        // Pa; kPa, MPa, GPa
  angle,         // returned in radians; deg, rad
  stiffness,     // Pa/m (normal stiffness of a joint); MPa/mm, GPa/m, ...
  velocity,      // m/s; mm/s, mm/min, um/s
  time,          // s; ms, us, min, h
  density,       // kg/m3; g/cm3
  force,         // N; kN, MN
};

// Parses a number with an optional unit suffix of the given dimension and returns its SI
// value (angles in radians). Without a suffix the number is taken as SI (angle: degrees,
// since nobody types radians). Throws std::invalid_argument naming the text on bad input,
// NaN or infinity.
double parse_quantity(std::string_view text, Dimension dim);

// Comma-separated list of quantities ("1MPa,5MPa,10MPa").
std::vector<double> parse_quantity_list(std::string_view text, Dimension dim);

// Human-readable SI unit of a dimension, for messages and headers.
const char* si_unit(Dimension dim);

} // namespace rj
