// The mesh importers through assimp, as rj-import reads a scan: the first byte picks the
// extension (STL, PLY, OBJ, OFF; STL and PLY in both their ASCII and binary forms come from the
// seeds). A mesh imports or is refused with std::runtime_error, and what imports has finite
// vertices and triangles that index them.
#include <array>
#include <cmath>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "surface/import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::array<const char*, 4> kExtensions = {".stl", ".ply", ".obj", ".off"};
  const auto file =
      rj::fuzz::as_file(data + 1, size - 1, kExtensions[data[0] % kExtensions.size()]);
  try {
    const rj::ImportedMesh in = rj::import_mesh(file);
    const rj::TriangleMesh& mesh = in.mesh;
    for (const auto& v : mesh.vertices)
      if (!v.allFinite()) rj::fuzz::broken("import_mesh returned a vertex that is not finite");
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] >= mesh.vertices.size())
          rj::fuzz::broken("import_mesh returned a triangle indexing past its vertices");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
