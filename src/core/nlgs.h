/* BCM core: one nonlinear Gauss-Seidel sweep over contact points (doc/Howto_bcm.rst, "Solver"),
   matrix-free: each
   point reads the current velocities of its two bodies, solves its one-contact law with its own
   3x3 Delassus block, and applies the impulse change to both bodies at once. */
#ifndef BCM_CORE_NLGS_H
#define BCM_CORE_NLGS_H

#include "core/cohesive_law.h"
#include "core/local_solver.h"
#include "core/prefetch.h"

#include <vector>

namespace bcm {

struct SolverBody {
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();    // current velocity iterate
  Mat3 inv_mass = Mat3::Zero();               // 1/m I for a cell, (1/M) e e^T for a wall on axis e
  Mat3 inv_inertia = Mat3::Zero();            // world frame
  Vec3 dp = Vec3::Zero(), dl = Vec3::Zero();  // impulse and angular impulse applied in this sweep
};

struct SolverContact {
  int a = 0, b = 0;         // bodies; the normal points from a to b
  Mat3 frame;               // rows t, s, n
  Vec3 ra, rb;              // lever arms from the bodies' centres of mass
  Mat3 W, Winv;             // Delassus block and its inverse
  double mu = 0.0;          // Coulomb friction
  double shift = 0.0;       // added to U_n: max(0, g)/h for a contact, the gap closes at most within the step (IQS)
  Vec3 r = Vec3::Zero();    // impulse on b, local (t, s, n)
  ContactStatus status = ContactStatus::open;
  // an intact bond point: ELASTIC, a stiff spring U + C r + bias = 0 (C the diagonal compliance in
  // (t, s, n), bias the spring's opening over h); or a rigid cohesive law with impulse caps a
  // (tension) and c (shear) of the step; or GLUED (rigid, no caps)
  enum Law { COULOMB, TRESCA, MOHR, GLUED, ELASTIC } law = COULOMB;
  double cap_n = 0.0, cap_t = 0.0;
  Vec3 compliance = Vec3::Zero(), bias = Vec3::Zero();
  int bond = -1;               // index of its bond, for the failure test
  bool capped = false;         // the last solve hit a cap (Tresca) or slid/opened (Mohr)
};

// LMGC90's 'Quad' convergence measures (doc/Howto_bcm.rst, "Convergence"), summed over one sweep's updates
struct QuadSums {
  double n = 0, wr2 = 0, du2 = 0, du2r2 = 0, wrr = 0, dur = 0;
  void add(const QuadSums &o)
  {
    n += o.n, wr2 += o.wr2, du2 += o.du2, du2r2 += o.du2r2, wrr += o.wrr, dur += o.dur;
  }
};

// the three LMGC90 ratios (each < 1 when converged at tolerance tol); the largest times tol
// is the residual reported
struct QuadNorm {
  double quad_dv = 0, quad_dvr = 0, mean_dvor = 0;
  bool converged = true;
  double residual(double tol) const { return tol * std::max({quad_dv, quad_dvr, std::fabs(mean_dvor)}); }
};
// wr_floor and wrr_floor bound |W R| and W R . R from below: without them a contact set that
// carries (almost) nothing, e.g. cells falling together, would never pass the relative test.
QuadNorm quad_norm(const QuadSums &s, double tol, double wr_floor = 0.0, double wrr_floor = 0.0);

// the elastic energy an ELASTIC point stores, r . C r / 2 (zero for the other laws)
inline double stored_energy(const SolverContact &c)
{
  return c.law == SolverContact::ELASTIC ? 0.5 * c.r.dot(c.compliance.cwiseProduct(c.r)) : 0.0;
}

// relative velocity of b with respect to a at the contact, local coordinates
Vec3 relative_velocity(const SolverContact &c, const std::vector<SolverBody> &bodies);

// apply impulse change dr (local) of contact c to its two bodies
void apply_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies);

// the Quad sums of one point's update from impulse r0 to r
void add_update(QuadSums &q, const Mat3 &W, const Vec3 &r0, const Vec3 &r);

class BodyBlocks;

// the impulse point c's law gives for b = U - W r, the velocity it would have without its own
// impulse (its shift is added here); sets c's status or capped flag, not c.r
Vec3 solve_point(SolverContact &c, Vec3 b);

// apply impulse change dr of point c to its bodies, through the blocks it touches (may be null)
void apply_point_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies, const BodyBlocks *blocks);

// the Quad sums of point c's update from r0 to c.r (an open contact staying open adds nothing)
void add_point_update(QuadSums &q, const SolverContact &c, const Vec3 &r0);

// one Gauss-Seidel update of point c: solve, apply the impulse change to its bodies (through
// the blocks it touches), add to the Quad sums q (null: the sweep is not measured)
void update_point(SolverContact &c, std::vector<SolverBody> &bodies, double relax, const BodyBlocks *blocks,
                  QuadSums *q);

// how many points ahead a sweep asks for what their updates read (doc/Howto_bcm.rst, "What a
// step costs": 2, 4, 8 and 16 were within the machine's scatter of each other)
constexpr std::size_t PREFETCH_AHEAD = 4;
// PREFETCH_AHEAD where the blocks' K^-1 do not stay in the caches, else 0: no hints
std::size_t prefetch_distance(const BodyBlocks *blocks);
// ask the caches for what the update of point c will read (core/prefetch.h)
void prefetch_point(const SolverContact &c, const std::vector<SolverBody> &bodies, const BodyBlocks *blocks);
// at position i of a sweep over `count` updates, the hints in two stages: the data of the point
// 2 `ahead` on, then, now that it is in the cache, what the update `ahead` on reads; point_at(j)
// is the point of the j-th update
template <class PointAt>
void prefetch_upcoming(std::size_t i, std::size_t count, std::size_t ahead, PointAt point_at,
                       const std::vector<SolverBody> &bodies, const BodyBlocks *blocks)
{
  if (ahead == 0) return;
  if (i + 2 * ahead < count) prefetch_bytes(&point_at(i + 2 * ahead), sizeof(SolverContact));
  if (i + ahead < count) prefetch_point(point_at(i + ahead), bodies, blocks);
}

// one sweep over contacts in `order`; returns the Quad sums of its updates, or zeros when not
// `measured` (only the sweeps the convergence test reads need them). With `blocks`, the points
// that touch a block move its cells together and its elastic points are solved with it
// (core/body_blocks.h).
QuadSums sweep(std::vector<SolverContact> &contacts, const std::vector<int> &order, std::vector<SolverBody> &bodies,
               double relax, const BodyBlocks *blocks = nullptr, bool measured = true);

}    // namespace bcm

#endif
