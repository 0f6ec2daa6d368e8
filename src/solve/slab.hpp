#pragma once
// One model cut into slabs, one per process (MPI ranks: docs/cluster.md), which step together
// and give, bit for bit, the steps of the whole model in one process.
//
// The neighbour build lays the particles out in layers one cell thick along the model's
// longest axis (the blocks of Interactions), and a block's pairs touch only its own and the
// next block's particles. A slab is a run of consecutive blocks that begins with an odd block.
// It holds, besides its own blocks, a copy of the block before (the previous slab's last, an
// even one) and of the block after (the next slab's first): the ghosts. Each step, every slab
// first receives its ghosts' positions and velocities from their owners, then steps all its
// blocks:
//   - the pairs of the block before are computed by both slabs that hold it, from the same
//     numbers, so each updates their histories alike, and this slab's first block receives
//     their loads first, as in the whole model, where that even block runs first;
//   - the pairs of its last block load the block after too; there those loads are dropped
//     (the next slab computes them again as the pairs of its block before);
//   - the ghosts move on incomplete loads, and are overwritten before the next step.
// Each particle's loads are so summed from the same terms in the same order as in the whole
// model, and every slab sums the walls' contacts of all slabs in the whole model's order.
// The few pairs that reach beyond the next block (bonds longer than a cell) run after all
// blocks, in the whole model's order, in every slab that owns one of their particles; the
// other particle, if not in the slab's blocks, is a far ghost, sent each step by its owner.
// Cracks are recorded by the slab that owns the pair's first particle.
//
// Neighbour builds are decided together (any slab's particles or a wall moved half the skin)
// and done on the whole model, gathered on every process from the slabs, which are then cut
// again: memory for the whole model is needed at each build, and the builds do not share
// their work. Smooth joints and an energy budget are not decomposed yet: cut_slab refuses
// them.
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "model/model.hpp"
#include "solve/cycle.hpp"

namespace rj {

// The operations between the processes that share a model: the tool gives MPI's, the tests an
// in-process stand-in. Every process calls each at the same points.
struct SlabLinks {
  int index = 0; // this process, in [0, count)
  int count = 1;
  // Sends to_previous to process index - 1 and to_next to index + 1 (where they exist) and
  // returns what those sent this one, {from_previous, from_next}: empty where none.
  std::function<std::pair<std::vector<double>, std::vector<double>>(
      const std::vector<double>& to_previous, const std::vector<double>& to_next)>
      swap_with_neighbours;
  // Every process's bytes, in process order, on every process.
  std::function<std::vector<std::vector<char>>(const std::vector<char>& mine)> gather_all;
};

struct Slab {
  Model model;              // this slab's blocks, the ghost blocks on either side, far ghosts
  int index = 0, count = 1; // which slab of how many
  // model's particles [0, block_particles) are the whole model's from first_particle on, in
  // blocks; those after them (far ghosts) are the whole model's far_ghosts, in order.
  uint32_t first_particle = 0, block_particles = 0;
  std::vector<uint32_t> far_ghosts;
  uint32_t owned_begin = 0; // this slab's own particles: [owned_begin, owned_end) of
  uint32_t owned_end = 0;   //   model.particles; a pair or bond is this slab's when its i is
  std::vector<uint32_t> bond_index; // the whole model's index of each of model.bonds
  // Each step, this slab sends the motion of its particles send_previous and send_next to
  // the neighbouring slabs and receives that of its ghosts receive_previous and receive_next.
  std::vector<uint32_t> send_previous, send_next, receive_previous, receive_next;
  // Of the whole model, alike in every slab: its sizes, its blocks, its applied loads, and
  // the cracks recorded before the cut (each slab's later ones are in model.cracks, with the
  // whole model's index of the broken bond in crack_bond).
  size_t whole_particles = 0, whole_bonds = 0;
  std::vector<uint32_t> whole_blocks;
  std::vector<AppliedLoad> whole_loads;
  std::vector<Crack> cracks_before;
  std::vector<uint32_t> crack_bond;
  std::vector<bool> known_broken; // by bond of model.bonds: broken when last looked at

  bool owns(uint32_t particle) const { return particle >= owned_begin && particle < owned_end; }
  // The whole model's index of model's particle k.
  uint32_t whole_index(uint32_t k) const {
    return k < block_particles ? first_particle + k : far_ghosts[k - block_particles];
  }
};

// The blocks at which slabs 1 .. count - 1 of the whole model begin (each odd), chosen so
// that each slab has about the same number of pairs and particles. Throws if the model has
// too few blocks for count slabs.
std::vector<uint32_t> slab_starts(const Model& whole, int count);

// Slab index of count of the whole model, whose neighbour lists must be built. Throws
// std::invalid_argument for what is not decomposed yet (smooth joints, an energy budget) and
// for too many slabs.
Slab cut_slab(const Model& whole, int index, int count);

// One time step of the slab, every process at once.
void step(Slab& slab, const SlabLinks& links);

// n time steps.
void cycle(Slab& slab, const SlabLinks& links, int64_t n);

// The whole model, with its neighbour lists as at the last build, gathered on every process
// from the slabs: what the whole model stepped in one process would be (its state file is
// the same, byte for byte).
Model gather_whole(const Slab& slab, const SlabLinks& links);

} // namespace rj
