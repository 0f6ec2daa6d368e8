// The material file (INI). It parses or is refused with std::runtime_error; what parses writes
// back to a text that parses to the same file.
#include <stdexcept>
#include <string>

#include "fuzz_input.hpp"
#include "io/material_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rj::MaterialFile m;
  try {
    m = rj::parse_material_text(text, "fuzz.ini");
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::string written = rj::material_file_text(m);
  rj::MaterialFile again;
  try {
    again = rj::parse_material_text(written, "written.ini");
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    rj::fuzz::broken("a material that parsed does not parse once written");
  }
  if (rj::material_file_text(again) != written)
    rj::fuzz::broken("a written material does not round-trip");
  return 0;
}
