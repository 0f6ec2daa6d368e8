#include "surface/topology.hpp"

#include <algorithm>
#include <numeric>

namespace rj {
namespace {

struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void join(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | b;
}

} // namespace

MeshDefects repair_mesh(TriangleMesh& mesh) {
  MeshDefects d;
  const double diag2 = mesh.bounds().extent().squaredNorm();
  const double min_area = 1e-14 * diag2;
  // Duplicates by sorting the corner triples (a hash set was the slowest step on 1 M triangles);
  // the first of equal triangles is kept, the rest keep their order.
  std::vector<char> drop(mesh.triangles.size(), 0);
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> sorted;
  sorted.reserve(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || mesh.area(t) <= min_area) {
      ++d.degenerate_removed;
      drop[t] = 1;
      continue;
    }
    std::array<uint32_t, 3> key = tri;
    std::sort(key.begin(), key.end());
    sorted.emplace_back(key, static_cast<uint32_t>(t));
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first) {
      drop[sorted[k].second] = 1;
      ++d.duplicate_removed;
    }
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!drop[t]) kept.push_back(mesh.triangles[t]);
  mesh.triangles = std::move(kept);
  remove_unused_vertices(mesh);

  std::vector<uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  DisjointSets pieces(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(t[k], t[(k + 1) % 3]));
    pieces.join(t[0], t[1]);
    pieces.join(t[1], t[2]);
  }
  std::sort(edges.begin(), edges.end());
  // A hole is a closed loop of boundary edges; the free edges of a fin standing on an inner
  // edge form an open chain and are not one.
  DisjointSets loops(mesh.vertices.size());
  std::vector<uint32_t> boundary_degree(mesh.vertices.size(), 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const size_t uses = j - i;
    if (uses == 1) {
      ++d.boundary_edges;
      const auto a = static_cast<uint32_t>(edges[i] >> 32),
                 b = static_cast<uint32_t>(edges[i] & 0xffffffffu);
      loops.join(a, b);
      ++boundary_degree[a];
      ++boundary_degree[b];
    } else if (uses > 2) {
      ++d.non_manifold_edges;
    }
    i = j;
  }
  std::vector<char> open_chain(mesh.vertices.size(), 0);
  for (uint32_t v = 0; v < mesh.vertices.size(); ++v)
    if (boundary_degree[v] % 2) open_chain[loops.find(v)] = 1;
  size_t loop_count = 0;
  for (uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    if (boundary_degree[v] && loops.find(v) == v && !open_chain[v]) ++loop_count;
    if (pieces.find(v) == v) ++d.pieces;
  }
  d.holes = loop_count > d.pieces ? loop_count - d.pieces : 0;
  return d;
}

} // namespace rj
