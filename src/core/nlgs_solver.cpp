/* BCM core: the nonlinear Gauss-Seidel solver of one time step. */
#include "core/nlgs_solver.h"

#include "core/body_blocks.h"
#include "core/contact_groups.h"
#include "core/random.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

namespace bcm {

void apply_warm_start(std::vector<SolverContact> &contacts, std::vector<SolverBody> &bodies, RankExchange &exchange,
                      const BodyBlocks *blocks)
{
  exchange.begin_sweep(bodies);
  if (blocks) blocks->settle(contacts, bodies);
  exchange.settled(bodies);
  for (const auto &c : contacts)
    if (c.r.squaredNorm() > 0.0 && !(blocks && blocks->solves(c))) apply_point_impulse(c, c.r, bodies, blocks);
  exchange.end_sweep(bodies);
}

void split_phases(const std::vector<int> &order, const std::vector<char> &is_shared, int nphases, int own,
                  std::vector<std::vector<int>> &phase_points)
{
  phase_points.resize(nphases);
  for (auto &p : phase_points) p.clear();
  long long nshared = 0;
  for (int k : order) nshared += is_shared[k];
  const long long nfree = (long long)order.size() - nshared;
  // phase sizes n_p: own's n_own + nshared = every other's
  std::vector<long long> quota(nphases, 0);
  if (nphases == 1) {
    quota[0] = nfree;
  } else {
    const long long even = (nfree + nshared) / nphases;
    quota[own] = std::max(0LL, even - nshared);
    const long long rest = nfree - quota[own];
    for (int p = 0, q = 0; p < nphases; p++)
      if (p != own) quota[p] = rest / (nphases - 1) + (q++ < rest % (nphases - 1));
  }
  int phase = 0;
  long long filled = 0;    // unshared points in `phase` so far
  for (int k : order) {
    if (is_shared[k]) {
      phase_points[own].push_back(k);
      continue;
    }
    while (phase < nphases - 1 && filled >= quota[phase]) phase++, filled = 0;
    phase_points[phase].push_back(k);
    filled++;
  }
}

NlgsResult nlgs_solve(std::vector<SolverContact> &contacts, const std::vector<int> &order,
                      std::vector<SolverBody> &bodies, const NlgsOptions &opt, RankExchange &exchange,
                      long long npoints_global, const BodyBlocks *blocks, const std::vector<int> *tile_of)
{
  NlgsResult res;
  res.converged = npoints_global == 0;
  Rng rng = stream(opt.seed, opt.stream_index);
  // the points the blocks solve are not swept
  std::vector<int> swept;
  swept.reserve(order.size());
  for (int k : order)
    if (!(blocks && blocks->solves(contacts[k]))) swept.push_back(k);
  SweepSequence sequence(opt.order, swept, contacts, tile_of);
  ContactGroups groups;
  std::vector<int> group_order;
  if (opt.group_inner > 0) groups.build(contacts, swept, bodies, blocks);

  // Gauss-Seidel between ranks: which points are shared with other ranks' sweeps
  const int nphases = exchange.phases();
  std::vector<char> is_shared, group_shared;    // per point, per group
  std::vector<std::vector<int>> phase_parts, fixed_parts[2];    // the latter: forward, backward
  if (nphases > 1) {
    is_shared.assign(contacts.size(), 0);
    for (int k : swept) is_shared[k] = exchange.shared(contacts[k]);
    group_shared.assign(groups.ngroups(), 0);
    for (int g = 0; g < groups.ngroups(); g++) group_shared[g] = is_shared[groups.points_of(g).front()];
  }

  // a fixed order (forward, or its reverse) is split into phases once per step; in random order
  // the phases come in a random order too, the same on every rank, so that no rank's shared
  // points always come first (doc/Howto_bcm.rst, "Parallel scheme")
  const bool fixed = sequence.fixed();
  Rng phase_rng = stream(opt.phase_seed, opt.stream_index);
  std::vector<int> phase_order(nphases);
  std::iota(phase_order.begin(), phase_order.end(), 0);

  // the relaxation in use: halved for the rest of the step once the residual has stalled
  double relax = opt.relax, best = std::numeric_limits<double>::infinity();
  int best_at = 0;
  while (!res.converged && res.sweeps < opt.max_sweeps) {
    const std::vector<int> *ord = &sequence.next(res.sweeps, rng);
    // the Quad sums of the sweeps the test does not read are not summed
    const bool checked = (res.sweeps + 1) % opt.check_every == 0 || res.sweeps + 1 == opt.max_sweeps;
    // what a sweep visits: the points, or their groups (a group's points share their bodies, so
    // that they are all shared or none)
    const bool grouped = opt.group_inner > 0;
    if (grouped) groups.order(*ord, group_order);
    const std::vector<int> &visit = grouped ? group_order : *ord;
    auto sweep_part = [&](const std::vector<int> &part) {
      if (!grouped) return sweep(contacts, part, bodies, relax, blocks, checked);
      return groups.sweep(contacts, part, bodies, relax, blocks, opt.group_inner, opt.group_tol, checked);
    };
    exchange.begin_sweep(bodies);
    QuadSums q;
    if (nphases == 1) {
      q = sweep_part(visit);
    } else {
      // the ranks sweep their shared points in turn, a phase each
      std::vector<std::vector<int>> *parts = &phase_parts;
      if (fixed) parts = &fixed_parts[sequence.backward(res.sweeps)];
      if (!fixed || parts->empty())
        split_phases(visit, grouped ? group_shared : is_shared, nphases, exchange.own_phase(), *parts);
      if (!fixed) shuffle(phase_order.data(), nphases, phase_rng);
      for (int p = 0; p < nphases; p++) {
        q.add(sweep_part((*parts)[phase_order[p]]));
        if (p + 1 < nphases) exchange.end_phase(bodies);
      }
    }
    exchange.end_sweep(bodies);
    res.sweeps++;
    if (checked) {
      double s[6] = {q.n, q.wr2, q.du2, q.du2r2, q.wrr, q.dur};
      exchange.sum(s, 6);
      QuadSums qa;
      qa.n = s[0], qa.wr2 = s[1], qa.du2 = s[2], qa.du2r2 = s[3], qa.wrr = s[4], qa.dur = s[5];
      const QuadNorm norm = quad_norm(qa, opt.tol, opt.wr_floor, opt.wrr_floor);
      res.residual = norm.residual(opt.tol);
      res.energy_scale = qa.wrr;
      res.converged = norm.converged;
      // a residual that has not fallen by a tenth in stall_sweeps is a cycle of the sweeps, not
      // a slow convergence (doc/Howto_bcm.rst, "Solver and convergence")
      if (res.residual < 0.9 * best) best = res.residual, best_at = res.sweeps;
      if (opt.stall_sweeps > 0 && res.relaxed_at == 0 && res.sweeps - best_at >= opt.stall_sweeps)
        relax = 0.5 * opt.relax, res.relaxed_at = res.sweeps;
    }
  }
  if (blocks) {
    // the blocks' cells as the exact K^-1 moves them (core/body_blocks.h), made known between
    // ranks like a sweep's changes, then the bonds' impulses from them
    exchange.begin_sweep(bodies);
    blocks->refine(bodies);
    exchange.end_sweep(bodies);
    blocks->update_elastic(contacts, bodies);
  }
  return res;
}

}    // namespace bcm
