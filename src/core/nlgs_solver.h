/* BCM core: the nonlinear Gauss-Seidel solver of one time step (doc/Howto_bcm.rst, "Solver"):
   sweeps over the contact points until LMGC90's Quad norm passes the tolerance. What couples
   the sweeps of several MPI ranks sits behind RankExchange, so the same loop runs serially in
   the unit tests and in parallel in fix bcm/nscd. */
#ifndef BCM_CORE_NLGS_SOLVER_H
#define BCM_CORE_NLGS_SOLVER_H

#include "core/nlgs.h"
#include "core/sweep_sequence.h"

#include <cstdint>
#include <vector>

namespace bcm {

struct NlgsOptions {
  double tol = 1.0e-4;        // Quad norm tolerance
  int max_sweeps = 1000;      // sweeps at the most
  int check_every = 10;       // sweeps between convergence checks
  double relax = 1.0;         // omega in (0, 1]
  // the rest of a step is swept with relax / 2 once its residual has not fallen by a tenth in
  // this many sweeps (0: never)
  int stall_sweeps = 300;
  SweepOrder order = SweepOrder::alternate;
  std::uint64_t seed = 12345;        // random order: the stream (seed, stream_index)
  std::uint64_t stream_index = 0;    // e.g. the time step
  // random order between ranks in turn: the phases' order of each sweep, drawn from the stream
  // (phase_seed, stream_index), which must be the same on every rank
  std::uint64_t phase_seed = 12345;
  // points between the same two bodies or blocks solved together (core/contact_groups.h), at
  // most group_inner iterations each per sweep (0: point by point), to group_tol of their impulses
  int group_inner = 0;
  double group_tol = 1.0e-3;
  // floors of |W R| and W R . R in the Quad norm: the contact set carrying (almost) nothing
  // converges too
  double wr_floor = 0.0, wrr_floor = 0.0;
};

struct NlgsResult {
  int sweeps = 0;
  double residual = 0.0;    // tol times the largest Quad ratio at the last check
  bool converged = false;
  int relaxed_at = 0;       // the sweep after which relax was halved (0: it was not)
  // sum of W R . R over the points of the last check (an energy, J): tol times it is the energy
  // the stopping test allows a sweep to change (MeanDVoR), the energy tolerance of the step
  double energy_scale = 0.0;
};

// What couples ranks: called around every sweep, and to sum the convergence measures.
// The serial exchange does nothing.
class RankExchange {
 public:
  virtual ~RankExchange() = default;
  virtual void begin_sweep(std::vector<SolverBody> &) {}
  virtual void end_sweep(std::vector<SolverBody> &) {}
  virtual void sum(double *, int) {}
  // Gauss-Seidel between ranks (doc/Howto_bcm.rst, "Parallel scheme"): a sweep runs in phases();
  // a point on a body that other ranks' points move too (shared) is swept in this rank's
  // own_phase() only, the others in any phase, and end_phase makes the changes of a phase known
  // to every rank before the next one starts. One phase: the sweep is swept whole.
  virtual int phases() const { return 1; }
  virtual int own_phase() const { return 0; }
  virtual bool shared(const SolverContact &) const { return false; }
  virtual void end_phase(std::vector<SolverBody> &) {}
  // at the start of a step: the blocks have settled, no impulse is applied yet
  virtual void settled(std::vector<SolverBody> &) {}
};

// the items (points or groups of points) of `order` for each of `nphases` phases, each in the
// order of `order`: a shared item in `own` only; the others spread so that every phase has about
// the same share of this rank's items, own's fewer by its shared ones (while the ranks sweep
// their shared items in turn, the others sweep unshared ones)
void split_phases(const std::vector<int> &order, const std::vector<char> &is_shared, int nphases, int own,
                  std::vector<std::vector<int>> &phase_points);

// apply the contacts' starting impulses r (the warm start) to the bodies; with blocks, first
// their elastic points' impulses for the free velocities (BodyBlocks::settle)
void apply_warm_start(std::vector<SolverContact> &contacts, std::vector<SolverBody> &bodies, RankExchange &exchange,
                      const BodyBlocks *blocks = nullptr);

// sweep `contacts` in `order` (the forward order; alternate sweeps reverse it) until converged
// or max_sweeps; npoints_global is the number of points over all ranks (0: nothing to solve);
// blocks (may be null): the cells solved together with their elastic points; tile_of (order
// random_tiles; indexed like contacts): each point's tile
NlgsResult nlgs_solve(std::vector<SolverContact> &contacts, const std::vector<int> &order,
                      std::vector<SolverBody> &bodies, const NlgsOptions &options, RankExchange &exchange,
                      long long npoints_global, const BodyBlocks *blocks = nullptr,
                      const std::vector<int> *tile_of = nullptr);

}    // namespace bcm

#endif
