#pragma once
// Numbers for the tools' JSON output, at the precision the tools have always printed them with.
#include <charconv>
#include <cmath>
#include <system_error>

namespace rj::cli {

// v as printf would print it with "%.<precision>g" (general) or "%.<precision>f" (fixed), read
// back. nlohmann::json writes a double in its shortest form that reads back exactly, so the
// output keeps the digits it had when it was printed with printf (a genesis time in
// milliseconds, not to 1e-16 s). Non-finite values pass through: nlohmann writes them as null.
inline double printed(double v, int precision,
                      std::chars_format format = std::chars_format::general) {
  if (!std::isfinite(v)) return v;
  char text[400]; // "%.<p>f" of the largest double: 309 digits before the point
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, v, format, precision);
  if (r.ec != std::errc()) return v;
  double out = v;
  std::from_chars(text, r.ptr, out);
  return out;
}

} // namespace rj::cli
