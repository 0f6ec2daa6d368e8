#include "surface/mesh.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace rj {

Eigen::Vector3d TriangleMesh::area_vector(size_t t) const {
  const Eigen::Vector3d& a = corner(t, 0);
  return 0.5 * (corner(t, 1) - a).cross(corner(t, 2) - a);
}

Eigen::Vector3d TriangleMesh::unit_normal(size_t t) const {
  const Eigen::Vector3d v = area_vector(t);
  const double n = v.norm();
  return n > 0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}

double TriangleMesh::total_area() const {
  double sum = 0;
  for (size_t t = 0; t < triangles.size(); ++t) sum += area(t);
  return sum;
}

double TriangleMesh::projected_area() const {
  double sum = 0;
  for (size_t t = 0; t < triangles.size(); ++t) sum += area_vector(t).z();
  return sum;
}

Bounds TriangleMesh::bounds() const {
  Bounds b;
  const double inf = std::numeric_limits<double>::infinity();
  b.min = Eigen::Vector3d::Constant(inf);
  b.max = Eigen::Vector3d::Constant(-inf);
  auto grow = [&](const Eigen::Vector3d& p) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  };
  if (triangles.empty()) {
    for (const auto& p : vertices) grow(p);
  } else {
    for (const auto& t : triangles)
      for (uint32_t v : t) grow(vertices[v]);
  }
  if (!(b.min.x() <= b.max.x())) b.min = b.max = Eigen::Vector3d::Zero();
  return b;
}

namespace {

struct ExactKey {
  double x, y, z;
  bool operator==(const ExactKey& o) const { return std::memcmp(this, &o, sizeof(ExactKey)) == 0; }
};

struct ExactKeyHash {
  size_t operator()(const ExactKey& k) const {
    uint64_t h = 1469598103934665603ull;
    uint64_t words[3];
    std::memcpy(words, &k, sizeof words);
    for (uint64_t w : words) {
      h ^= w + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return static_cast<size_t>(h);
  }
};

} // namespace

size_t weld_identical_vertices(TriangleMesh& mesh) {
  std::unordered_map<ExactKey, uint32_t, ExactKeyHash> index;
  index.reserve(mesh.vertices.size());
  std::vector<uint32_t> remap(mesh.vertices.size());
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(mesh.vertices.size() / 2);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    // +0.0 for −0.0 so that the bitwise comparison sees them as one point.
    const ExactKey key{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    auto [it, inserted] = index.try_emplace(key, static_cast<uint32_t>(kept.size()));
    if (inserted) kept.push_back(p);
    remap[i] = it->second;
  }
  for (auto& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v];
  const size_t removed = mesh.vertices.size() - kept.size();
  mesh.vertices = std::move(kept);
  return removed;
}

void remove_unused_vertices(TriangleMesh& mesh) {
  constexpr uint32_t unused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(mesh.vertices.size(), unused);
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t) remap[v] = 0;
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (remap[i] == unused) continue;
    remap[i] = static_cast<uint32_t>(kept.size());
    kept.push_back(mesh.vertices[i]);
  }
  for (auto& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v];
  mesh.vertices = std::move(kept);
}

} // namespace rj
