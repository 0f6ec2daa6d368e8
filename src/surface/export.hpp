#pragma once
// Writing joint surfaces. Every file is written whole or not at all (temporary + rename).
#include <filesystem>
#include <string>

#include "surface/mesh.hpp"

namespace rj {

enum class MeshFormat {
  vtp, // VTK XML PolyData (ParaView): triangles, cell "normal", point "height_m"
  stl, // binary STL
  stl_ascii,
  ply, // binary little-endian PLY
  ply_ascii,
  ply_points, // ASCII PLY of the vertices only (what photogrammetry exports)
  obj,
  off,
  gltf,    // glTF 2.0 with the buffer embedded (one file), by assimp's exporter
  glb,     // binary glTF, by assimp's exporter
  threemf, // 3MF, by assimp's exporter
};

// From the extension (.vtp .stl .ply .obj .off .gltf .glb .3mf, any case); binary where the
// format has both. Throws std::invalid_argument listing the extensions otherwise.
MeshFormat mesh_format_for(const std::filesystem::path& path);
std::string mesh_format_name(MeshFormat format);

// Coordinates are written as they are (metres for a conditioned surface), at full precision.
void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format);
inline void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
  write_mesh(mesh, path, mesh_format_for(path));
}

} // namespace rj
