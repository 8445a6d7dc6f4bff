/* BCM core: the cells that elastic bond points join (an intact grain, a fragment), solved as one
   body within the Gauss-Seidel sweeps (doc/Howto_bcm.rst, "Bond stiffness" and "Solver").
   For a block of n cells with masses M and elastic points of compliance C,
   K = M + sum_b H_b C_b^-1 H_b^T (6n x 6n) is inverted once per step. An impulse dr at a
   contact point on a cell of the block moves all its cells at once, dv = K^-1 H dr, and the
   elastic points' impulses follow the velocities, r_b = -C_b^-1 (U_b + bias_b): the bonds of a
   block are solved exactly, whatever the indeterminacy of a hyperstatic grain.
   The sweeps may read K^-1 in float, half the bytes (Storage; doc/Howto_bcm.rst, "What a step
   costs"). A bond's impulse is its opening velocity over a compliance some h^2 k S / m times
   smaller than the cells' response, so that a rounding of 1e-7 in the velocities would move it
   by that much more: the step's start (settle) and end (refine, from the impulses each block
   has taken) are then made with K's Cholesky factor in double, and the velocities the bonds'
   impulses are read from are those of the exact K^-1. */
#ifndef BCM_CORE_BODY_BLOCKS_H
#define BCM_CORE_BODY_BLOCKS_H

#include "core/cholesky_factor.h"
#include "core/nlgs.h"

#include <Eigen/Dense>

#include <vector>

namespace bcm {

class BodyBlocks {
 public:
  // a component of more cells is left to the point-by-point sweep (its dense K would not pay)
  static constexpr int MAX_CELLS = 64;

  // how the sweeps read K^-1: a float copy (with K's factor for the exact start and end of a
  // step), or K^-1 in double; by_size: in float where the rank's K^-1 in double would take more
  // than FLOAT_BYTES, in double below (doc/Howto_bcm.rst, "What a step costs")
  enum class Storage { by_size, in_float, in_double };
  // three quarters of a 32 MB last-level cache: float saved nothing at 17 MB a rank and 6 to 18%
  // from 30 MB on (doc/Howto_bcm.rst, "What a step costs")
  static constexpr double FLOAT_BYTES = 24e6;

  // join the bodies that ELASTIC points link; bodies' inv_mass and inv_inertia as the sweep
  // will use them (split masses included), every elastic point's compliance > 0
  void build(const std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies,
             Storage storage = Storage::by_size);

  int nblocks() const { return int(blocks.size()); }
  int block_of(int body) const { return body < int(block.size()) ? block[body] : -1; }
  // an elastic point inside a block: solved with the block, not swept
  bool solves(const SolverContact &c) const { return c.law == SolverContact::ELASTIC && block_of(c.b) >= 0; }
  // a point one of whose bodies is in a block
  bool touches(const SolverContact &c) const { return block_of(c.a) >= 0 || block_of(c.b) >= 0; }

  // the 3x3 Delassus block of point c, the blocks' elasticity included
  Mat3 delassus(const SolverContact &c, const std::vector<SolverBody> &bodies) const { return coupling(c, c, bodies); }
  // the relative velocity at point ci per unit impulse at point cj, H_i^T M^-1 H_j (a cell
  // outside a block, a wall: its own inverse mass)
  Mat3 coupling(const SolverContact &ci, const SolverContact &cj, const std::vector<SolverBody> &bodies) const;
  // impulse change dr (local) at point c: velocities of every cell of the blocks it touches,
  // the applied impulse of its two bodies (dp, dl)
  void apply_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies) const;
  // ask the caches for what point c's update will read and write: its bodies and, with
  // `response`, the K^-1 columns of the blocks it touches and their cells (core/prefetch.h)
  void prefetch(const SolverContact &c, const std::vector<SolverBody> &bodies, bool response) const;
  // at the start of a step, before any contact impulse: the blocks' velocities that their
  // elastic points give
  void settle(const std::vector<SolverContact> &points, std::vector<SolverBody> &bodies) const;
  // once the sweeps are done, before update_elastic: the cells' velocities as the exact K^-1
  // gives them from all the impulses the blocks have taken since settle (nothing to do for a
  // block read in double)
  void refine(std::vector<SolverBody> &bodies) const;
  // the elastic points' impulses from the velocities. They are functions of the velocities, not
  // iterates: the sweeps and the convergence test leave them out, and they are set once the
  // velocities are final. (The applied impulses dp, dl of a block's cells leave them out too:
  // between ranks a block's cells exchange velocity changes.)
  void update_elastic(std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies) const;

  // bytes held (what every block keeps of K, its index lists)
  double memory_bytes() const;
  // the blocks' K^-1 are too many to stay in the caches from one sweep to the next, so that the
  // sweeps gain by asking for them ahead (core/prefetch.h); below, the hints only cost
  bool beyond_caches() const { return kinv_bytes > HINT_BYTES; }
  // a quarter of a 32 MB last-level cache (doc/Howto_bcm.rst, "What a step costs")
  static constexpr double HINT_BYTES = 8e6;

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  struct Block {
    std::vector<int> cells;      // body indices; cell k has rows 6k..6k+5 (v, then w)
    std::vector<int> elastic;    // its elastic points
    bool in_float = false;
    Eigen::MatrixXd kinv;        // K^-1, for a block read in double
    // read in float: K^-1's float copy, K's factor, and the generalized impulses the sweeps have
    // applied to each cell since settle (written by the sweeps, which see the blocks as const)
    Eigen::MatrixXf kinv_float;
    CholeskyFactor factor;
    mutable Eigen::VectorXd applied;
  };
  // the 6 x 6 block of K^-1 coupling the cells in slots x and y of a block, as the sweeps read it
  Mat6 response_block(const Block &bl, int x, int y) const;
  // dv = K^-1 g over the block's cells (6 per cell), g the generalized impulse (force, torque)
  // on the cell in `slot`, as the sweeps see K^-1
  void response(const Block &bl, int slot, const double *g, double *dv) const;
  std::vector<int> block, slot;    // per body: its block (-1: none) and its index in it
  std::vector<Block> blocks;
  double kinv_bytes = 0.0;
};

// the Delassus blocks of all points and their inverses: through the blocks for points touching
// one; (W + C)^-1 for an elastic point swept on its own (zero for one its block solves);
// `regularize` adds regularize tr(W)/3 to the W of rigid bond points (TRESCA, MOHR, GLUED)
void prepare_points(std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies,
                    const BodyBlocks *blocks, double regularize = 0.0);

}    // namespace bcm

#endif
