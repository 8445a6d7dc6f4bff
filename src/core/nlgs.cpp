/* BCM core: nonlinear Gauss-Seidel sweep. */
#include "core/nlgs.h"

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

QuadSums sweep(std::vector<SolverContact> &contacts, const std::vector<int> &order, std::vector<SolverBody> &bodies,
               double relax)
{
  QuadSums q;
  for (int k : order) {
    SolverContact &c = contacts[k];
    // b = U - W r: the velocity this point would have without its own impulse
    Vec3 b = relative_velocity(c, bodies) - c.W * c.r;
    b.z() += c.shift;
    Vec3 r;
    c.status = signorini_coulomb(c.W, c.Winv, b, c.mu, r);
    if (relax != 1.0) r = relax * r + (1.0 - relax) * c.r;
    const Vec3 dr = r - c.r;
    if (r.squaredNorm() > 0.0 || c.r.squaredNorm() > 0.0) {
      const Vec3 du = c.W * dr, wr = c.W * r, rbar = 0.5 * (r + c.r);
      q.n += 1.0;
      q.wr2 += wr.squaredNorm();
      q.du2 += du.squaredNorm();
      q.du2r2 += du.squaredNorm() * rbar.squaredNorm();
      q.wrr += wr.dot(r);
      q.dur += rbar.dot(du);
    }
    if (dr.squaredNorm() > 0.0) apply_impulse(c, dr, bodies);
    c.r = r;
  }
  return q;
}

QuadNorm quad_norm(const QuadSums &s, double tol)
{
  QuadNorm qn;
  if (s.n <= 0.0 || s.wrr <= 0.0) return qn;    // nothing pushes: converged
  const double quad_wr = std::sqrt(s.wr2 / s.n), mean_wrr = s.wrr / s.n;
  qn.quad_dv = std::sqrt(s.du2 / s.n) / (quad_wr * tol);
  qn.quad_dvr = std::sqrt(s.du2r2 / s.n) / (mean_wrr * tol);
  qn.mean_dvor = s.dur / (s.wrr * tol);
  qn.converged = std::fabs(qn.mean_dvor) < 1.0 && qn.quad_dv < 1.0 && qn.quad_dvr < 1.0;
  return qn;
}

}    // namespace bcm
