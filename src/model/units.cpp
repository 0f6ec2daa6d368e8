#include "model/units.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rj {
namespace {

struct Suffix {
  const char* text;
  double factor;
};

// Longest suffixes first within a dimension so that "mm/s" is not read as "m".
const std::vector<Suffix>& suffixes(Dimension dim) {
  static const std::vector<Suffix> none{{"", 1.0}};
  static const std::vector<Suffix> dimensionless{{"%", 0.01}, {"", 1.0}};
  static const std::vector<Suffix> length{{"um", 1e-6}, {"mm", 1e-3}, {"cm", 1e-2},
                                          {"km", 1e3},  {"m", 1.0},   {"", 1.0}};
  static const std::vector<Suffix> stress{{"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9},
                                          {"Pa", 1.0},  {"", 1.0}};
  static const std::vector<Suffix> angle{
      {"deg", std::numbers::pi / 180.0}, {"rad", 1.0}, {"", std::numbers::pi / 180.0}};
  static const std::vector<Suffix> stiffness{
      {"GPa/mm", 1e12}, {"MPa/mm", 1e9}, {"kPa/mm", 1e6}, {"GPa/m", 1e9},
      {"MPa/m", 1e6},   {"kPa/m", 1e3},  {"Pa/m", 1.0},   {"", 1.0}};
  static const std::vector<Suffix> velocity{
      {"mm/min", 1e-3 / 60.0}, {"um/s", 1e-6}, {"mm/s", 1e-3}, {"cm/s", 1e-2},
      {"m/s", 1.0},            {"", 1.0}};
  static const std::vector<Suffix> time{{"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0},
                                        {"h", 3600.0}, {"s", 1.0},  {"", 1.0}};
  static const std::vector<Suffix> density{{"g/cm3", 1e3}, {"kg/m3", 1.0}, {"", 1.0}};
  static const std::vector<Suffix> force{{"kN", 1e3}, {"MN", 1e6}, {"N", 1.0}, {"", 1.0}};
  switch (dim) {
  case Dimension::dimensionless: return dimensionless;
  case Dimension::length: return length;
  case Dimension::stress: return stress;
  case Dimension::angle: return angle;
  case Dimension::stiffness: return stiffness;
  case Dimension::velocity: return velocity;
  case Dimension::time: return time;
  case Dimension::density: return density;
  case Dimension::force: return force;
  }
  return none;
}

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

} // namespace

const char* si_unit(Dimension dim) {
  switch (dim) {
  case Dimension::dimensionless: return "1";
  case Dimension::length: return "m";
  case Dimension::stress: return "Pa";
  case Dimension::angle: return "rad";
  case Dimension::stiffness: return "Pa/m";
  case Dimension::velocity: return "m/s";
  case Dimension::time: return "s";
  case Dimension::density: return "kg/m3";
  case Dimension::force: return "N";
  }
  return "";
}

double parse_quantity(std::string_view text_in, Dimension dim) {
  const std::string text = trim(text_in);
  if (text.empty()) throw std::invalid_argument("empty value where a number was expected");
  const char* begin = text.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin)
    throw std::invalid_argument("'" + text + "' is not a number (expected e.g. 5" +
                                (dim == Dimension::stress ? "MPa" : "") + ")");
  if (!std::isfinite(number)) throw std::invalid_argument("'" + text + "' is not a finite number");
  const std::string unit = trim(std::string_view(end));
  for (const Suffix& s : suffixes(dim)) {
    if (unit == s.text) return number * s.factor;
  }
  std::string allowed;
  for (const Suffix& s : suffixes(dim)) {
    if (*s.text) allowed += std::string(allowed.empty() ? "" : ", ") + s.text;
  }
  throw std::invalid_argument("'" + text + "': unknown unit '" + unit + "' for a " + si_unit(dim) +
                              " quantity (allowed: " + allowed + ")");
}

std::vector<double> parse_quantity_list(std::string_view text, Dimension dim) {
  std::vector<double> values;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    values.push_back(parse_quantity(text.substr(start, comma - start), dim));
    start = comma + 1;
  }
  return values;
}

} // namespace rj
