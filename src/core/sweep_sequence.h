/* BCM core: the order in which each Gauss-Seidel sweep visits its points (doc/Howto_bcm.rst,
   "Solver and convergence"): fixed (forward, alternate) or drawn anew for every sweep (random,
   random_cells, random_tiles). */
#ifndef BCM_CORE_SWEEP_SEQUENCE_H
#define BCM_CORE_SWEEP_SEQUENCE_H

#include "core/nlgs.h"
#include "core/random.h"

#include <vector>

namespace bcm {

// random: a permutation of the points per sweep; random_cells: of the points' first bodies, each
// body's points swept together in their order, which reads a cell's and its grain's data once
// for all its points instead of once per point; random_tiles: of tiles of points (e.g. cubes of
// space), each tile's points swept together in a permutation of their own, so that the grains'
// K^-1 a tile reads stay in the caches while it is swept
enum class SweepOrder { forward, alternate, random, random_cells, random_tiles };

class SweepSequence {
 public:
  // swept: the points in their forward order; tile_of (random_tiles; indexed like contacts): each
  // point's tile, any int; without it random_tiles is random
  SweepSequence(SweepOrder order, std::vector<int> swept, const std::vector<SolverContact> &contacts,
                const std::vector<int> *tile_of = nullptr);
  // the points of sweep number `sweep` (0, 1, ...) in their order; the random orders draw from rng
  const std::vector<int> &next(int sweep, Rng &rng);
  // the same points in the same order at every sweep of one parity
  bool fixed() const { return order == SweepOrder::forward || order == SweepOrder::alternate; }
  // sweep `sweep` runs backward (alternate, odd sweeps)
  bool backward(int sweep) const { return order == SweepOrder::alternate && sweep % 2; }

 private:
  SweepOrder order;
  std::vector<int> swept, reversed, shuffled;
  // random_cells, random_tiles: where the runs of points swept together start in `swept`, and
  // its size at the end; the runs in their order of this sweep
  std::vector<int> run_start, runs;
};

}    // namespace bcm

#endif
