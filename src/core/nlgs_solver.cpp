/* BCM core: the nonlinear Gauss-Seidel solver of one time step. */
#include "core/nlgs_solver.h"

#include "core/random.h"

#include <utility>

namespace bcm {

void apply_warm_start(const std::vector<SolverContact> &contacts, std::vector<SolverBody> &bodies,
                      RankExchange &exchange)
{
  exchange.begin_sweep(bodies);
  for (const auto &c : contacts)
    if (c.r.squaredNorm() > 0.0) apply_impulse(c, c.r, bodies);
  exchange.end_sweep(bodies);
}

NlgsResult nlgs_solve(std::vector<SolverContact> &contacts, const std::vector<int> &order,
                      std::vector<SolverBody> &bodies, const NlgsOptions &opt, RankExchange &exchange,
                      long long npoints_global)
{
  NlgsResult res;
  res.converged = npoints_global == 0;
  Rng rng = stream(opt.seed, opt.stream_index);
  const std::vector<int> backward(order.rbegin(), order.rend());
  std::vector<int> shuffled = order;
  while (!res.converged && res.sweeps < opt.max_sweeps) {
    const std::vector<int> *ord = &order;
    if (opt.order == SweepOrder::alternate && (res.sweeps % 2)) ord = &backward;
    if (opt.order == SweepOrder::random) {
      for (int k = int(shuffled.size()) - 1; k > 0; k--) std::swap(shuffled[k], shuffled[int(uniform01(rng) * (k + 1))]);
      ord = &shuffled;
    }
    exchange.begin_sweep(bodies);
    const QuadSums q = sweep(contacts, *ord, bodies, opt.relax);
    exchange.end_sweep(bodies);
    res.sweeps++;
    if (res.sweeps % opt.check_every == 0 || res.sweeps == opt.max_sweeps) {
      double s[6] = {q.n, q.wr2, q.du2, q.du2r2, q.wrr, q.dur};
      exchange.sum(s, 6);
      QuadSums qa;
      qa.n = s[0], qa.wr2 = s[1], qa.du2 = s[2], qa.du2r2 = s[3], qa.wrr = s[4], qa.dur = s[5];
      const QuadNorm norm = quad_norm(qa, opt.tol, opt.wr_floor, opt.wrr_floor);
      res.residual = norm.residual(opt.tol);
      res.converged = norm.converged;
    }
  }
  return res;
}

}    // namespace bcm
