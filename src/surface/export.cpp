#include "surface/export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>
#include <cctype>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "io/atomic_file.hpp"
#include "io/vtk_xml.hpp"

namespace rj {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

template <class T> void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T)); // the build targets little-endian machines only
  out.append(bytes, sizeof(T));
}

std::ostringstream text_stream() {
  std::ostringstream s;
  s.precision(17);
  return s;
}

std::string stl_binary(const TriangleMesh& m) {
  // An 80-byte header that does not start with "solid", so readers do not take it for ASCII.
  const std::string title = "rockjoint joint surface, metres";
  std::string out = title + std::string(80 - title.size(), ' ');
  put<uint32_t>(out, static_cast<uint32_t>(m.triangle_count()));
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Eigen::Vector3d n = m.unit_normal(t);
    for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(n[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(m.corner(t, c)[k]));
    put<uint16_t>(out, 0);
  }
  return out;
}

std::string stl_ascii(const TriangleMesh& m) {
  auto s = text_stream();
  s << "solid joint\n";
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Eigen::Vector3d n = m.unit_normal(t);
    s << "facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& p = m.corner(t, c);
      s << "vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    s << "endloop\nendfacet\n";
  }
  s << "endsolid joint\n";
  return s.str();
}

std::string ply(const TriangleMesh& m, bool binary, bool faces) {
  auto s = text_stream();
  s << "ply\nformat " << (binary ? "binary_little_endian" : "ascii")
    << " 1.0\ncomment rockjoint joint surface, metres\nelement vertex " << m.vertex_count()
    << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (faces)
    s << "element face " << m.triangle_count() << "\nproperty list uchar int vertex_indices\n";
  s << "end_header\n";
  std::string out = s.str();
  if (binary) {
    for (const auto& p : m.vertices)
      for (int k = 0; k < 3; ++k) put<double>(out, p[k]);
    for (const auto& t : m.triangles) {
      put<uint8_t>(out, 3);
      for (uint32_t v : t) put<int32_t>(out, static_cast<int32_t>(v));
    }
    return out;
  }
  auto body = text_stream();
  for (const auto& p : m.vertices) body << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  if (faces)
    for (const auto& t : m.triangles) body << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return out + body.str();
}

std::string obj(const TriangleMesh& m) {
  auto s = text_stream();
  s << "# rockjoint joint surface, metres\n";
  for (const auto& p : m.vertices) s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& t : m.triangles)
    s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return s.str();
}

std::string off(const TriangleMesh& m) {
  auto s = text_stream();
  s << "OFF\n" << m.vertex_count() << ' ' << m.triangle_count() << " 0\n";
  for (const auto& p : m.vertices) s << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& t : m.triangles) s << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v =
        (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(table[(v >> (6 * k)) & 63]);
  }
  if (i < bytes.size()) {
    uint32_t v = uint8_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= uint8_t(bytes[i + 1]) << 8;
    out.push_back(table[(v >> 18) & 63]);
    out.push_back(table[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// glTF 2.0 with one embedded buffer: float positions (the format has no doubles) then
// uint32 indices.
std::string gltf(const TriangleMesh& m) {
  std::string buffer;
  const Bounds b = m.bounds();
  for (const auto& p : m.vertices)
    for (int k = 0; k < 3; ++k) put<float>(buffer, static_cast<float>(p[k]));
  const size_t index_offset = buffer.size();
  for (const auto& t : m.triangles)
    for (uint32_t v : t) put<uint32_t>(buffer, v);
  using nlohmann::json;
  auto as_float = [](const Eigen::Vector3d& v) {
    return json::array(
        {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
  };
  json doc = {
      {"asset", {{"version", "2.0"}, {"generator", "rockjoint"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", json::array({0})}}})},
      {"nodes", json::array({{{"mesh", 0}}})},
      {"meshes",
       json::array(
           {{{"primitives",
              json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}})}}})},
      {"buffers",
       json::array({{{"byteLength", buffer.size()},
                     {"uri", "data:application/octet-stream;base64," + base64(buffer)}}})},
      {"bufferViews",
       json::array(
           {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", index_offset}, {"target", 34962}},
            {{"buffer", 0},
             {"byteOffset", index_offset},
             {"byteLength", buffer.size() - index_offset},
             {"target", 34963}}})},
      {"accessors", json::array({{{"bufferView", 0},
                                  {"componentType", 5126},
                                  {"count", m.vertex_count()},
                                  {"type", "VEC3"},
                                  {"min", as_float(b.min)},
                                  {"max", as_float(b.max)}},
                                 {{"bufferView", 1},
                                  {"componentType", 5125},
                                  {"count", 3 * m.triangle_count()},
                                  {"type", "SCALAR"}}})},
  };
  return doc.dump();
}

void write_vtp_surface(const TriangleMesh& m, const std::filesystem::path& path) {
  vtk::PolyData data;
  data.points.reserve(3 * m.vertex_count());
  std::vector<double> height;
  for (const auto& p : m.vertices) {
    data.points.insert(data.points.end(), {p.x(), p.y(), p.z()});
    height.push_back(p.z());
  }
  std::vector<double> normals;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    for (uint32_t v : m.triangles[t]) data.polys.connectivity.push_back(v);
    data.polys.offsets.push_back(static_cast<int64_t>(data.polys.connectivity.size()));
    const Eigen::Vector3d n = m.unit_normal(t);
    normals.insert(normals.end(), {n.x(), n.y(), n.z()});
  }
  data.point_data.push_back({"height_m", 1, std::move(height)});
  data.cell_data.push_back({"normal", 3, std::move(normals)});
  vtk::write_vtp(path, data);
}

// assimp writes the file itself: export beside the target, then rename, so that a failure
// leaves no partial file.
void write_with_assimp(const TriangleMesh& m, const std::filesystem::path& path, const char* id) {
  aiScene scene;
  // The mesh hangs from a child of the root: assimp's 3MF exporter only writes the root's
  // children as objects.
  scene.mRootNode = new aiNode("scene");
  auto* node = new aiNode("joint");
  node->mParent = scene.mRootNode;
  node->mMeshes = new unsigned[1]{0};
  node->mNumMeshes = 1;
  scene.mRootNode->addChildren(1, &node);
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  auto* mesh = new aiMesh();
  scene.mMeshes = new aiMesh* [1] { mesh };
  scene.mNumMeshes = 1;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = 0;
  mesh->mNumVertices = static_cast<unsigned>(m.vertex_count());
  mesh->mVertices = new aiVector3D[m.vertex_count()];
  for (size_t i = 0; i < m.vertex_count(); ++i)
    mesh->mVertices[i] =
        aiVector3D(static_cast<ai_real>(m.vertices[i].x()), static_cast<ai_real>(m.vertices[i].y()),
                   static_cast<ai_real>(m.vertices[i].z()));
  mesh->mNumFaces = static_cast<unsigned>(m.triangle_count());
  mesh->mFaces = new aiFace[m.triangle_count()];
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    aiFace& f = mesh->mFaces[t];
    f.mNumIndices = 3;
    f.mIndices = new unsigned[3]{m.triangles[t][0], m.triangles[t][1], m.triangles[t][2]};
  }
  namespace fs = std::filesystem;
  std::string name = path.stem().string();
  name.insert(0, 1, '.');
  name += ".tmp" + std::to_string(::getpid());
  name += path.extension().string();
  const fs::path tmp = path.parent_path() / name;
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, id, tmp.string()) != AI_SUCCESS) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + exporter.GetErrorString());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

} // namespace

MeshFormat mesh_format_for(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".vtp") return MeshFormat::vtp;
  if (ext == ".stl") return MeshFormat::stl;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".gltf") return MeshFormat::gltf;
  if (ext == ".glb") return MeshFormat::glb;
  if (ext == ".3mf") return MeshFormat::threemf;
  throw std::invalid_argument(path.string() + ": unknown output format '" + ext +
                              "' (expected .vtp, .stl, .ply, .obj, .off, .gltf, .glb or .3mf)");
}

std::string mesh_format_name(MeshFormat format) {
  switch (format) {
  case MeshFormat::vtp:
    return "vtp";
  case MeshFormat::stl:
    return "stl-binary";
  case MeshFormat::stl_ascii:
    return "stl-ascii";
  case MeshFormat::ply:
    return "ply-binary";
  case MeshFormat::ply_ascii:
    return "ply-ascii";
  case MeshFormat::ply_points:
    return "ply-points";
  case MeshFormat::obj:
    return "obj";
  case MeshFormat::off:
    return "off";
  case MeshFormat::gltf:
    return "gltf";
  case MeshFormat::glb:
    return "glb";
  case MeshFormat::threemf:
    return "3mf";
  }
  return "?";
}

void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format) {
  switch (format) {
  case MeshFormat::vtp:
    return write_vtp_surface(mesh, path);
  case MeshFormat::stl:
    return write_file_atomic(path, stl_binary(mesh));
  case MeshFormat::stl_ascii:
    return write_file_atomic(path, stl_ascii(mesh));
  case MeshFormat::ply:
    return write_file_atomic(path, ply(mesh, true, true));
  case MeshFormat::ply_ascii:
    return write_file_atomic(path, ply(mesh, false, true));
  case MeshFormat::ply_points:
    return write_file_atomic(path, ply(mesh, false, false));
  case MeshFormat::obj:
    return write_file_atomic(path, obj(mesh));
  case MeshFormat::off:
    return write_file_atomic(path, off(mesh));
  case MeshFormat::gltf:
    return write_file_atomic(path, gltf(mesh));
  case MeshFormat::glb:
    return write_with_assimp(mesh, path, "glb2");
  case MeshFormat::threemf:
    return write_with_assimp(mesh, path, "3mf");
  }
}

} // namespace rj
