#pragma once
// Reading joint surfaces from files: any mesh format assimp reads (STL ASCII/binary, OBJ,
// PLY ASCII/binary, OFF, glTF/GLB, 3MF, ...) and VTK PolyData (.vtp).
#include <filesystem>
#include <string>

#include "surface/mesh.hpp"

namespace rj {

struct ImportedMesh {
  TriangleMesh mesh;             // in the file's units, not yet conditioned
  std::string format;            // what read it: "vtp" or assimp's importer for the extension
  size_t meshes = 0;             // meshes merged (each with its node transform)
  size_t point_cloud_points = 0; // > 0: the file had points only and they were triangulated
};

// Merges every mesh of the scene with its node transform, splits polygons into triangles, joins
// vertices with identical coordinates, and triangulates a point-only scan (2.5-D Delaunay).
// Throws std::runtime_error with one line naming the file and the problem: missing, empty,
// unreadable format, no triangles and no points, NaN or infinite coordinates.
ImportedMesh import_mesh(const std::filesystem::path& path);

// For later stages (specimen, joint insertion): reads a surface rj-import wrote (.vtp, .stl,
// .ply, .obj, ...) as it is, already conditioned and in metres. Same errors as import_mesh.
TriangleMesh load_surface(const std::filesystem::path& path);

} // namespace rj
