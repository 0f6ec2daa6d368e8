#pragma once
// Defects of a scanned mesh that conditioning repairs (degenerate and duplicate triangles) or
// only reports (non-manifold edges, holes).
#include <cstddef>

#include "surface/mesh.hpp"

namespace rj {

struct MeshDefects {
  size_t degenerate_removed = 0; // zero-area triangles (collinear or repeated corners)
  size_t duplicate_removed = 0;  // triangles on the same three vertices as an earlier one
  size_t turned = 0;             // triangles wound against their neighbours, turned over
  size_t non_manifold_edges = 0; // edges shared by more than two triangles
  size_t boundary_edges = 0;     // edges of one triangle only
  size_t holes = 0;              // closed boundary loops beyond one outline per piece
  size_t pieces = 0;             // connected pieces (by shared vertices)
};

// Removes degenerate and duplicate triangles (and the vertices left unused), winds every
// triangle like its neighbours (the largest piece keeps its winding, so the side a scan's
// triangles face stays up), then counts the topological defects of what remains. A triangle is
// degenerate when its area is below 1e-14 × the squared diagonal of the mesh's bounding box.
MeshDefects repair_mesh(TriangleMesh& mesh);

} // namespace rj
