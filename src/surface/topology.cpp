#include "surface/topology.hpp"

#include <algorithm>
#include <limits>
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

// Turns triangles so that neighbours across every two-triangle edge traverse it in opposite
// directions (breadth first from each piece's first triangle), then turns whole pieces so that
// each faces the same way as the largest. Returns the number of triangles turned.
size_t orient_consistently(TriangleMesh& mesh) {
  const size_t n = mesh.triangles.size();
  struct Use {
    uint64_t key;
    uint32_t triangle;
    bool forward; // traversed from the lower vertex index to the higher
    bool operator<(const Use& o) const {
      return key < o.key || (key == o.key && triangle < o.triangle);
    }
  };
  std::vector<Use> uses;
  uses.reserve(3 * n);
  for (uint32_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      uses.push_back({edge_key(a, b), t, a < b});
    }
  std::sort(uses.begin(), uses.end());
  constexpr uint32_t none = std::numeric_limits<uint32_t>::max();
  // Up to 3 neighbours per triangle, and whether each shares the edge in the same direction.
  std::vector<uint32_t> neighbour(3 * n, none);
  std::vector<char> same_direction(3 * n, 0);
  std::vector<uint8_t> degree(n, 0);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      const Use &p = uses[i], &q = uses[i + 1];
      const bool same = p.forward == q.forward;
      neighbour[3 * p.triangle + degree[p.triangle]] = q.triangle;
      same_direction[3 * p.triangle + degree[p.triangle]++] = same;
      neighbour[3 * q.triangle + degree[q.triangle]] = p.triangle;
      same_direction[3 * q.triangle + degree[q.triangle]++] = same;
    }
    i = j;
  }
  std::vector<char> flip(n, 0), seen(n, 0);
  std::vector<uint32_t> piece_of(n), queue;
  std::vector<Eigen::Vector3d> piece_facing;
  std::vector<double> piece_area;
  for (uint32_t start = 0; start < n; ++start) {
    if (seen[start]) continue;
    const auto piece = static_cast<uint32_t>(piece_facing.size());
    piece_facing.emplace_back(Eigen::Vector3d::Zero());
    piece_area.push_back(0);
    seen[start] = 1;
    queue.assign(1, start);
    while (!queue.empty()) {
      const uint32_t t = queue.back();
      queue.pop_back();
      piece_of[t] = piece;
      const Eigen::Vector3d av = mesh.area_vector(t);
      piece_facing[piece] += flip[t] ? Eigen::Vector3d(-av) : av;
      piece_area[piece] += av.norm();
      for (int k = 0; k < degree[t]; ++k) {
        const uint32_t u = neighbour[3 * t + k];
        if (seen[u]) continue; // a conflict here means a non-orientable piece: leave it
        seen[u] = 1;
        flip[u] = static_cast<char>(flip[t] ^ same_direction[3 * t + k]);
        queue.push_back(u);
      }
    }
  }
  const size_t largest = static_cast<size_t>(
      std::max_element(piece_area.begin(), piece_area.end()) - piece_area.begin());
  size_t turned = 0;
  for (uint32_t t = 0; t < n; ++t) {
    const bool piece_against =
        piece_of[t] != largest && piece_facing[piece_of[t]].dot(piece_facing[largest]) < 0;
    if (flip[t] != piece_against) {
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      ++turned;
    }
  }
  return turned;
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
  if (!mesh.triangles.empty()) d.turned = orient_consistently(mesh);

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
