/* BCM core: nonlinear Gauss-Seidel sweep. */
#include "core/nlgs.h"

#include "core/body_blocks.h"

#include <cmath>

namespace bcm {

Vec3 relative_velocity(const SolverContact &c, const std::vector<SolverBody> &bodies)
{
  const SolverBody &a = bodies[c.a], &b = bodies[c.b];
  return c.frame * ((b.v + b.w.cross(c.rb)) - (a.v + a.w.cross(c.ra)));
}

void apply_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies)
{
  const Vec3 p = c.frame.transpose() * dr;    // world impulse on b, -p on a
  SolverBody &a = bodies[c.a], &b = bodies[c.b];
  const Vec3 lb = c.rb.cross(p), la = c.ra.cross(p);
  b.v += b.inv_mass * p;
  b.w += b.inv_inertia * lb;
  b.dp += p;
  b.dl += lb;
  a.v -= a.inv_mass * p;
  a.w -= a.inv_inertia * la;
  a.dp -= p;
  a.dl -= la;
}

void add_update(QuadSums &q, const Mat3 &W, const Vec3 &r0, const Vec3 &r)
{
  const Vec3 du = W * (r - r0), wr = W * r, rbar = 0.5 * (r + r0);
  q.n += 1.0;
  q.wr2 += wr.squaredNorm();
  q.du2 += du.squaredNorm();
  q.du2r2 += du.squaredNorm() * rbar.squaredNorm();
  q.wrr += wr.dot(r);
  q.dur += rbar.dot(du);
}

Vec3 solve_point(SolverContact &c, Vec3 b)
{
  b.z() += c.shift;
  Vec3 r;
  if (c.law == SolverContact::COULOMB) c.status = signorini_coulomb(c.W, c.Winv, b, c.mu, r);
  else if (c.law == SolverContact::ELASTIC) r = -(c.Winv * (b + c.bias)), c.capped = false;
  else if (c.law == SolverContact::GLUED) r = -(c.Winv * b), c.capped = false;
  else if (c.law == SolverContact::TRESCA)
    c.capped = cohesive_tresca(c.W, c.Winv, b, c.cap_n, c.cap_t, r) != BondStatus::glued;
  else c.capped = !cohesive_mohr_coulomb(c.W, c.Winv, b, c.cap_n, c.cap_t, r);
  return r;
}

void apply_point_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies, const BodyBlocks *blocks)
{
  if (dr.squaredNorm() == 0.0) return;
  if (blocks && blocks->touches(c)) blocks->apply_impulse(c, dr, bodies);
  else apply_impulse(c, dr, bodies);
}

void add_point_update(QuadSums &q, const SolverContact &c, const Vec3 &r0)
{
  // an open contact that stays open does not count
  if (c.r.squaredNorm() > 0.0 || r0.squaredNorm() > 0.0 || c.law != SolverContact::COULOMB) add_update(q, c.W, r0, c.r);
}

void update_point(SolverContact &c, std::vector<SolverBody> &bodies, double relax, const BodyBlocks *blocks,
                  QuadSums *q)
{
  // b = U - W r: the velocity this point would have without its own impulse
  Vec3 r = solve_point(c, relative_velocity(c, bodies) - c.W * c.r);
  if (relax != 1.0) r = relax * r + (1.0 - relax) * c.r;
  const Vec3 r0 = c.r;
  c.r = r;
  if (q) add_point_update(*q, c, r0);
  apply_point_impulse(c, r - r0, bodies, blocks);
}

std::size_t prefetch_distance(const BodyBlocks *blocks)
{
  return blocks && blocks->beyond_caches() ? PREFETCH_AHEAD : 0;
}

void prefetch_point(const SolverContact &c, const std::vector<SolverBody> &bodies, const BodyBlocks *blocks)
{
  if (blocks && blocks->touches(c)) {
    // an open contact mostly stays open and moves nothing: its blocks' columns are not asked for
    blocks->prefetch(c, bodies, c.law != SolverContact::COULOMB || c.r.squaredNorm() > 0.0);
    return;
  }
  prefetch_bytes(&bodies[c.a], sizeof(SolverBody), true);
  prefetch_bytes(&bodies[c.b], sizeof(SolverBody), true);
}

QuadSums sweep(std::vector<SolverContact> &contacts, const std::vector<int> &order, std::vector<SolverBody> &bodies,
               double relax, const BodyBlocks *blocks, bool measured)
{
  QuadSums q;
  QuadSums *qp = measured ? &q : nullptr;
  const std::size_t n = order.size(), ahead = prefetch_distance(blocks);
  const auto point_at = [&](std::size_t j) -> const SolverContact & { return contacts[order[j]]; };
  for (std::size_t i = 0; i < n; i++) {
    prefetch_upcoming(i, n, ahead, point_at, bodies, blocks);
    SolverContact &c = contacts[order[i]];
    if (!(blocks && blocks->solves(c))) update_point(c, bodies, relax, blocks, qp);
  }
  return q;
}

QuadNorm quad_norm(const QuadSums &s, double tol, double wr_floor, double wrr_floor)
{
  QuadNorm qn;
  if (s.n <= 0.0) return qn;    // no contact carries anything: converged
  const double quad_wr = std::max(std::sqrt(s.wr2 / s.n), wr_floor);
  const double mean_wrr = std::max(s.wrr / s.n, wrr_floor);
  if (!(quad_wr > 0.0 && mean_wrr > 0.0)) return qn;
  qn.quad_dv = std::sqrt(s.du2 / s.n) / (quad_wr * tol);
  qn.quad_dvr = std::sqrt(s.du2r2 / s.n) / (mean_wrr * tol);
  qn.mean_dvor = s.dur / (s.n * mean_wrr * tol);
  qn.converged = std::fabs(qn.mean_dvor) < 1.0 && qn.quad_dv < 1.0 && qn.quad_dvr < 1.0;
  return qn;
}

}    // namespace bcm
