#pragma once
// Everything that decides the next step of a simulation, in one value.
#include <cstdint>
#include <memory>
#include <vector>

#include "contact/crack.hpp"
#include "contact/linear_contact.hpp"
#include "contact/parallel_bond.hpp"
#include "contact/smooth_joint.hpp"
#include "model/energy_ledger.hpp"
#include "model/material.hpp"
#include "model/particles.hpp"
#include "model/wall.hpp"

namespace rj {

struct JointSurface; // joint/joint_surface.hpp

// A pair of particles close enough to interact before the next neighbour-list build, or
// joined by a bond. i < j; contact forces are computed as acting on j. A pair across the
// joint (particles of opposite sides) is always a smooth joint, never a linear contact.
struct Pair {
  uint32_t i, j;
  int32_t bond;  // index into Model::bonds, or -1
  int32_t joint; // index into Model::smooth_joints, or -1
};

struct WallContact {
  uint32_t particle;
  uint32_t wall;
  LinearContact contact;     // force on the particle
  Vec3 force = Vec3::Zero(); // force on the particle this step (N)
  double stiffness = 0.0;    // kn while touching this step, else 0
};

// A constant external load on one particle (e.g. a cantilever's tip load).
struct AppliedLoad {
  uint32_t particle; // index (renumbered when particles are reordered)
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
};

// The neighbour structures: rebuilt from positions when a particle or a wall has moved more
// than half the skin since the last build.
//
// Forces are added straight into the particles, without atomics and in an order that does
// not depend on the thread count: particles are split into blocks of consecutive indices
// (layers of cells after a spatial reordering) and pairs, sorted by (i, j), are grouped by
// the block of i. A block's pairs touch only its own and the next block's particles, so an
// odd block runs once the even blocks on either side of it are done; each thread takes a run
// of consecutive blocks; the few pairs that reach further run serially.
struct Interactions {
  std::vector<Pair> pairs;             // by block of i, then (i, j); leftovers last
  std::vector<LinearContact> contacts; // one per pair
  std::vector<uint32_t> block_begin;   // particles of block b: [block_begin[b], block_begin[b+1])
  std::vector<uint32_t> block_pairs;   // pairs of block b: [block_pairs[b], block_pairs[b+1]);
                                       // pairs from block_pairs.back() on are the leftovers
  std::vector<WallContact> wall_contacts; // sorted by particle
  std::vector<Vec3> wall_point_at_build;  // each wall's point at the last build
  bool built = false;
  // Damping frames (derived from the bonds, never saved): each particle's cluster of grains
  // joined by intact parallel bonds, labelled by the cluster's first particle, or no_cluster
  // for a grain on its own; rebuilt when the bonds change or the particles are renumbered.
  static constexpr uint32_t no_cluster = UINT32_MAX;
  std::vector<uint32_t> cluster;
  std::vector<uint32_t> cluster_labels; // the labels in use, increasing
  bool clusters_current = false;
  std::vector<Vec3> cluster_velocity; // by label: the cluster's mean velocity this step (m/s)
  std::vector<double> cluster_mass;   // by label (kg); scratch of the same sums
  // By smooth joint, two each: the triangles of the joint surface last found under its lower
  // and its upper wall (never saved: any value is only where the next look-up starts).
  std::vector<uint32_t> joint_wall_triangles;
  // By unit of the step (an even block and the odd block before it), the seconds it took,
  // smoothed over the steps (never saved: only how the step is shared among the threads).
  std::vector<double> unit_seconds;
};

struct Model {
  Particles particles;
  std::vector<Wall> walls;
  std::vector<ParallelBond> bonds;
  // Pairs across the joint: the bonded ones always, the others while they are neighbours;
  // in the order of their particles' ids.
  std::vector<SmoothJoint> smooth_joints;
  // The joint surface in model coordinates, when the specimen has one: the normals of smooth
  // joints that form during the run come from it.
  std::shared_ptr<const JointSurface> joint;
  std::vector<Crack> cracks;
  std::vector<AppliedLoad> loads;
  Material material;
  Vec3 gravity = Vec3::Zero(); // m/s2
  // Local damping acts on each particle's motion relative to its bond cluster's mean motion
  // in a jointed specimen (Interactions::cluster), absolute velocities otherwise and for a
  // grain on its own. Damping absolute velocities would drag a block that moves as a whole,
  // as the forces on its particles fluctuate.

  // Forces of gouge grains on the particles above the joint in the last step (N; derived,
  // not saved): with the smooth joints' forces, the load across the joint.
  Vec3 gouge_load_on_upper = Vec3::Zero();

  EnergyLedger energy; // kept by the solver while energy.on

  double time = 0.0; // s
  int64_t step = 0;
  double dt = 0.0; // s; set by the solver when auto_timestep
  bool auto_timestep = true;
  double timestep_safety = 0.8;
  double critical_dt = 0.0; // s, at the last neighbour-list build
  double skin = 0.0;        // m; 0: chosen from the radii at the first build
  bool reorder = true;      // reorder particles in space at neighbour-list builds
  uint64_t seed = 1;        // for bond strengths and genesis
  int64_t last_build_step = -1;

  Interactions interactions;
};

} // namespace rj
