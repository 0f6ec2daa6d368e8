#pragma once
// What every mesh reader promises of what it returns: finite vertices, and triangles whose
// corners are among them.
#include "fuzz_input.hpp"
#include "surface/mesh.hpp"

namespace rj::fuzz {

inline void check_mesh(const TriangleMesh& mesh) {
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) broken("a mesh reader returned a vertex that is not finite");
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] >= mesh.vertices.size())
        broken("a mesh reader returned a triangle indexing past its vertices");
}

} // namespace rj::fuzz
