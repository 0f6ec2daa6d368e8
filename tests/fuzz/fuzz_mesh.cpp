// The mesh importers through assimp, as rj-import reads a scan: the first byte picks the
// extension (STL, PLY, OBJ, OFF; STL and PLY in both their ASCII and binary forms come from the
// seeds). A mesh imports or is refused with std::runtime_error, and what imports has finite
// vertices and triangles that index them.
#include <array>
#include <cmath>
#include <stdexcept>

#include "check_mesh.hpp"
#include "fuzz_input.hpp"
#include "surface/import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::array<const char*, 4> kExtensions = {".stl", ".ply", ".obj", ".off"};
  const auto file =
      rj::fuzz::as_file(data + 1, size - 1, kExtensions[data[0] % kExtensions.size()]);
  try {
    rj::fuzz::check_mesh(rj::import_mesh(file).mesh);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
