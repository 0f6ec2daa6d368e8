#pragma once
// Bond clusters: the grains joined, directly or through others, by intact parallel bonds. A
// jointed specimen's blocks, and the fragments that break off them, are its clusters; local
// damping acts on each particle's motion relative to its cluster's.
#include "model/model.hpp"

namespace rj {

// Labels every particle with its cluster (the cluster's lowest particle index) in
// m.interactions.cluster, or Interactions::no_cluster for a grain without intact bonds; and
// the labels in use, in increasing order, in m.interactions.cluster_labels.
void label_clusters(Model& m);

} // namespace rj
