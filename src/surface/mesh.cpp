#include "surface/mesh.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>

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

uint64_t bits(double v) {
  v += 0.0; // −0.0 becomes +0.0: the two are one point
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  return h ^ (h >> 33);
}

} // namespace

size_t weld_identical_vertices(TriangleMesh& mesh) {
  // Open addressing over the kept vertices' indices: a 1-million-triangle STL brings 3 million
  // corners, and std::unordered_map's node allocations made this the slowest step of an import.
  const size_t n = mesh.vertices.size();
  size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  constexpr uint32_t empty = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> slots(capacity, empty);
  std::vector<uint32_t> remap(n);
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    const uint64_t bx = bits(p.x()), by = bits(p.y()), bz = bits(p.z());
    size_t slot = mix(bx ^ mix(by ^ mix(bz))) & (capacity - 1);
    while (true) {
      const uint32_t k = slots[slot];
      if (k == empty) {
        slots[slot] = static_cast<uint32_t>(kept.size());
        remap[i] = static_cast<uint32_t>(kept.size());
        kept.push_back(p);
        break;
      }
      const Eigen::Vector3d& q = kept[k];
      if (bits(q.x()) == bx && bits(q.y()) == by && bits(q.z()) == bz) {
        remap[i] = k;
        break;
      }
      slot = (slot + 1) & (capacity - 1);
    }
  }
  for (auto& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v];
  const size_t removed = n - kept.size();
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
