#include "surface/import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "io/isolated.hpp"
#include "io/vtk_xml.hpp"
#include "surface/ply_header.hpp"
#include "surface/triangulate.hpp"

namespace rj {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path.string() + ": is a directory, expected a mesh file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec)
    throw std::runtime_error(path.string() + ": empty file");
}

void check_finite(const TriangleMesh& mesh, const std::filesystem::path& path) {
  size_t bad = 0;
  for (const auto& p : mesh.vertices) bad += p.allFinite() ? 0 : 1;
  if (bad)
    throw std::runtime_error(path.string() + ": " + std::to_string(bad) + " of " +
                             std::to_string(mesh.vertices.size()) +
                             " vertices have NaN or infinite coordinates");
}

struct SceneMerger {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> loose_points; // vertices of meshes without triangles
  size_t meshes = 0;

  // Reserving for the whole scene first: growing vectors of 3 million corners cost a second.
  void reserve(const aiScene& scene) {
    size_t vertices = 0, faces = 0;
    for (unsigned k = 0; k < scene.mNumMeshes; ++k) {
      vertices += scene.mMeshes[k]->mNumVertices;
      faces += scene.mMeshes[k]->mNumFaces;
    }
    mesh.vertices.reserve(vertices);
    mesh.triangles.reserve(faces);
  }

  void visit(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
      ++meshes;
      const auto base = static_cast<uint32_t>(mesh.vertices.size());
      size_t triangles = 0;
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        // Points and lines carry no surface; polygons were split by aiProcess_Triangulate.
        if (face.mNumIndices != 3) continue;
        for (int c = 0; c < 3; ++c)
          if (face.mIndices[c] >= m.mNumVertices)
            throw std::runtime_error("a face refers to a vertex that does not exist");
        mesh.triangles.push_back(
            {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
        ++triangles;
      }
      for (unsigned v = 0; v < m.mNumVertices; ++v) {
        const aiVector3D p = world * m.mVertices[v];
        const Eigen::Vector3d q(p.x, p.y, p.z);
        if (triangles)
          mesh.vertices.push_back(q);
        else
          loose_points.push_back(q);
      }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(scene, *node.mChildren[c], world);
  }
};

TriangleMesh polydata_to_mesh(const vtk::PolyData& data) {
  TriangleMesh mesh;
  mesh.vertices.reserve(data.point_count());
  for (size_t i = 0; i < data.point_count(); ++i)
    mesh.vertices.emplace_back(data.points[3 * i], data.points[3 * i + 1], data.points[3 * i + 2]);
  const auto& polys = data.polys;
  int64_t begin = 0;
  const auto n = static_cast<int64_t>(data.point_count());
  for (int64_t end : polys.offsets) {
    if (end < begin || end > static_cast<int64_t>(polys.connectivity.size()))
      throw std::runtime_error("polygon offsets out of order");
    for (int64_t k = begin; k < end; ++k)
      if (polys.connectivity[k] < 0 || polys.connectivity[k] >= n)
        throw std::runtime_error("polygon refers to a point that does not exist");
    // Fan triangulation: rj-import writes triangles; other writers' polygons are convex facets.
    for (int64_t k = begin + 1; k + 1 < end; ++k)
      mesh.triangles.push_back({static_cast<uint32_t>(polys.connectivity[begin]),
                                static_cast<uint32_t>(polys.connectivity[k]),
                                static_cast<uint32_t>(polys.connectivity[k + 1])});
    begin = end;
  }
  return mesh;
}

// What the assimp child sends back: counts, then the arrays as they lie in memory (the parent
// is the same program on the same machine).
struct MergedScene {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> loose_points;
  uint64_t meshes = 0;

  template <class T> static void put(std::string& out, const std::vector<T>& v) {
    const uint64_t n = v.size();
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out.append(reinterpret_cast<const char*>(v.data()), n * sizeof(T));
  }
  template <class T> static void take(const std::string& in, size_t& at, std::vector<T>& v) {
    uint64_t n = 0;
    if (in.size() - at < sizeof n) throw std::runtime_error("mesh reader: short answer");
    std::memcpy(&n, in.data() + at, sizeof n);
    at += sizeof n;
    if (n > (in.size() - at) / sizeof(T)) throw std::runtime_error("mesh reader: short answer");
    v.resize(n);
    if (n > 0)
      std::memcpy(static_cast<void*>(v.data()), in.data() + at, n * sizeof(T)); // not on null
    at += n * sizeof(T);
  }
  std::string to_bytes() const {
    std::string out(reinterpret_cast<const char*>(&meshes), sizeof meshes);
    put(out, mesh.vertices);
    put(out, mesh.triangles);
    put(out, loose_points);
    return out;
  }
  static MergedScene from_bytes(const std::string& in) {
    MergedScene s;
    if (in.size() < sizeof s.meshes) throw std::runtime_error("mesh reader: short answer");
    std::memcpy(&s.meshes, in.data(), sizeof s.meshes);
    size_t at = sizeof s.meshes;
    take(in, at, s.mesh.vertices);
    take(in, at, s.mesh.triangles);
    take(in, at, s.loose_points);
    return s;
  }
};

// Reads a mesh file with assimp and merges its scene (run in the child).
std::string merged_scene(const std::filesystem::path& path) {
  Assimp::Importer importer;
  // Joining identical vertices is done after, across meshes and ignoring per-corner normals.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    throw std::runtime_error(why);
  }
  SceneMerger merger;
  merger.reserve(*scene);
  merger.visit(*scene, *scene->mRootNode, aiMatrix4x4());
  MergedScene merged;
  merged.mesh = std::move(merger.mesh);
  merged.loose_points = std::move(merger.loose_points);
  merged.meshes = merger.meshes;
  return merged.to_bytes();
}

// The first bytes of a file, at most limit of them.
std::string read_head(const std::filesystem::path& path, size_t limit) {
  std::ifstream in(path, std::ios::binary);
  std::string head(limit, '\0');
  in.read(head.data(), static_cast<std::streamsize>(limit));
  head.resize(static_cast<size_t>(in.gcount()));
  return head;
}

// A PLY header longer than this is refused (no end_header within it): real ones are a few
// hundred bytes, with comments a few kilobytes.
constexpr size_t kPlyHeaderBytes = 1 << 20;

} // namespace

ImportedMesh import_mesh(const std::filesystem::path& path) {
  check_file(path);
  ImportedMesh out;
  std::vector<Eigen::Vector3d> loose_points;
  if (lower_extension(path) == ".vtp") {
    out.format = "vtp";
    vtk::PolyData data = vtk::read_vtp(path);
    out.mesh = polydata_to_mesh(data);
    out.meshes = 1;
    if (out.mesh.triangles.empty()) {
      loose_points = std::move(out.mesh.vertices);
      out.mesh.vertices.clear();
    }
  } else {
    // Assimp's PLY reader, which it also picks by content whatever the extension, cannot be
    // trusted with a broken header (surface/ply_header.hpp).
    if (const std::string head = read_head(path, kPlyHeaderBytes); looks_like_ply(head))
      check_ply_header(head, std::filesystem::file_size(path), path.string());
    // Assimp runs in a child process (io/isolated.hpp): a file that crashes or hangs it gives
    // an error line. The child sends back the merged mesh.
    const double timeout_s =
        60.0 + 2.0 * static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    std::string bytes;
    try {
      bytes = run_isolated([&] { return merged_scene(path); }, timeout_s);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path.string() + ": cannot read as a mesh (" + e.what() + ")");
    }
    MergedScene scene = MergedScene::from_bytes(bytes);
    out.format = lower_extension(path).substr(1);
    out.mesh = std::move(scene.mesh);
    out.meshes = scene.meshes;
    loose_points = std::move(scene.loose_points);
  }
  check_finite(out.mesh, path);
  if (out.mesh.triangles.empty()) {
    TriangleMesh cloud;
    cloud.vertices = std::move(loose_points);
    check_finite(cloud, path);
    if (cloud.vertices.empty())
      throw std::runtime_error(path.string() + ": contains no triangles and no points");
    weld_identical_vertices(cloud);
    out.point_cloud_points = cloud.vertices.size();
    try {
      out.mesh = triangulate_point_cloud(cloud.vertices);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path.string() + ": " + e.what());
    }
  }
  weld_identical_vertices(out.mesh);
  return out;
}

TriangleMesh load_surface(const std::filesystem::path& path) {
  return import_mesh(path).mesh;
}

} // namespace rj
