#include "solve/clusters.hpp"

#include <numeric>
#include <vector>

namespace rj {
namespace {

uint32_t root(std::vector<uint32_t>& parent, uint32_t k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]]; // path halving
  return k;
}

} // namespace

void label_clusters(Model& m) {
  const size_t n = m.particles.size();
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<bool> bonded(n, false);
  for (const ParallelBond& b : m.bonds) {
    if (!b.intact()) continue;
    bonded[b.i] = bonded[b.j] = true;
    const uint32_t a = root(parent, b.i), c = root(parent, b.j);
    // The lower index becomes the root, so each root is its cluster's lowest particle.
    if (a < c)
      parent[c] = a;
    else if (c < a)
      parent[a] = c;
  }
  std::vector<uint32_t>& cluster = m.interactions.cluster;
  std::vector<uint32_t>& labels = m.interactions.cluster_labels;
  cluster.resize(n);
  labels.clear();
  for (uint32_t k = 0; k < n; ++k) {
    cluster[k] = bonded[k] ? root(parent, k) : Interactions::no_cluster;
    if (cluster[k] == k) labels.push_back(k);
  }
  m.interactions.clusters_current = true;
}

} // namespace rj
