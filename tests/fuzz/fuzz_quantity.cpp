// Unit-suffixed numbers as the tools' options take them ("5MPa", "2mm", "1MPa,5MPa"). The first
// byte picks the dimension. A quantity parses to a finite SI value or is refused with
// std::invalid_argument; a list of one is that quantity.
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "fuzz_input.hpp"
#include "model/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  constexpr int kDimensions = 9;
  const auto dim = static_cast<rj::Dimension>(data[0] % kDimensions);
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  bool single = false;
  double value = 0.0;
  try {
    value = rj::parse_quantity(text, dim);
    if (!std::isfinite(value))
      rj::fuzz::broken("parse_quantity returned a value that is not finite");
    single = true;
  } catch (const std::invalid_argument&) {
  }
  try {
    const std::vector<double> list = rj::parse_quantity_list(text, dim);
    if (list.empty()) rj::fuzz::broken("parse_quantity_list returned no value without refusing");
    for (double v : list)
      if (!std::isfinite(v))
        rj::fuzz::broken("parse_quantity_list returned a value that is not finite");
    if (single && text.find(',') == std::string_view::npos &&
        (list.size() != 1 || list[0] != value))
      rj::fuzz::broken("a list of one quantity differs from the quantity");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
