/* BCM core: contact points solved in groups within a Gauss-Seidel sweep. */
#include "core/contact_groups.h"

#include "core/body_blocks.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace bcm {
namespace {

const BodyBlocks &no_blocks()
{
  static const BodyBlocks none;
  return none;
}

}    // namespace

void ContactGroups::active_set_step(const Group &g, std::vector<SolverContact> &points)
{
  // Taking each point's status as known (open: r = 0; stick: U = 0; slide: U_n = 0 with r on the
  // cone along its present direction), the group's conditions are linear: r_i = E_i y_i with y_i
  // the point's unknowns (3 sticking, r_n sliding, none open) and P_i (U_i + shift) = 0 the
  // rows it imposes. Solve, correct the statuses the solution violates, solve again, a few times
  // at most. The solution is kept only once it is consistent; the passes that follow polish the
  // slide directions.
  const int m = int(g.points.size());
  // free: the velocities without the group's impulses, shift included; slide_dir: a sliding
  // point's r / r_n
  auto &[u, r0, free, slide_dir, rnew, unew, status, offset, A, rhs, y, now] = scratch;
  free.resize(m), slide_dir.resize(m), rnew.resize(m), unew.resize(m), status.resize(m), offset.resize(m + 1);
  for (int i = 0; i < m; i++) {
    const SolverContact &c = points[g.points[i]];
    free[i] = u[i];
    for (int j = 0; j < m; j++) free[i] -= g.W[i * m + j] * points[g.points[j]].r;
    free[i].z() += c.shift;
    status[i] = c.status;
    if (status[i] == ContactStatus::slide) {
      if (c.r.z() > 0.0) slide_dir[i] = c.r / c.r.z();
      else status[i] = ContactStatus::stick;
    }
  }
  for (int pass = 0; pass < 8; pass++) {
    offset[0] = 0;
    for (int i = 0; i < m; i++)
      offset[i + 1] = offset[i] + (status[i] == ContactStatus::stick ? 3 : status[i] == ContactStatus::slide ? 1 : 0);
    const int n = offset[m];
    if (n == 0) return;    // all open: the Gauss-Seidel passes have it
    A.resize(n, n);    // every entry is set below
    rhs.resize(n);
    for (int i = 0; i < m; i++) {
      const int ni = offset[i + 1] - offset[i];
      if (ni == 0) continue;
      for (int j = 0; j < m; j++) {
        const int nj = offset[j + 1] - offset[j];
        if (nj == 0) continue;
        const Mat3 &w = g.W[i * m + j];
        if (ni == 3 && nj == 3) A.block<3, 3>(offset[i], offset[j]) = w;
        else if (ni == 3) A.block<3, 1>(offset[i], offset[j]) = w * slide_dir[j];
        else if (nj == 3) A.block<1, 3>(offset[i], offset[j]) = w.row(2);
        else A(offset[i], offset[j]) = w.row(2).dot(slide_dir[j]);
      }
      if (ni == 3) rhs.segment<3>(offset[i]) = -free[i];
      else rhs[offset[i]] = -free[i].z();
    }
    y = A.partialPivLu().solve(rhs);
    if (!y.allFinite()) {
      // a singular group (points a rigid cell makes indeterminate): the smallest change from the
      // present impulses, so that their share stays what the sweeps made it
      now.resize(n);
      for (int i = 0; i < m; i++) {
        const Vec3 &r = points[g.points[i]].r;
        if (offset[i + 1] - offset[i] == 3) now.segment<3>(offset[i]) = r;
        else if (offset[i + 1] > offset[i]) now[offset[i]] = r.z();
      }
      y = now + A.completeOrthogonalDecomposition().solve(rhs - A * now);
      if (!y.allFinite()) return;
    }
    double scale = 0.0;
    for (int i = 0; i < m; i++) {
      const int ni = offset[i + 1] - offset[i];
      rnew[i] = ni == 3 ? Vec3(y.segment<3>(offset[i])) : ni == 1 ? Vec3(y[offset[i]] * slide_dir[i]) : Vec3::Zero();
      scale = std::max(scale, std::fabs(rnew[i].z()));
    }
    const double slack = 1e-9 * scale;
    for (int i = 0; i < m; i++) {
      unew[i] = free[i];
      for (int j = 0; j < m; j++) unew[i] += g.W[i * m + j] * rnew[j];
    }
    bool consistent = true;
    for (int i = 0; i < m; i++) {
      const SolverContact &c = points[g.points[i]];
      const Vec3 &r = rnew[i];
      ContactStatus next = status[i];
      if (status[i] == ContactStatus::open) {
        if (unew[i].z() < -slack * c.W.trace()) next = ContactStatus::stick;    // it would close
      } else if (r.z() < -slack) {
        next = ContactStatus::open;    // it would pull
      } else if (status[i] == ContactStatus::stick && r.head<2>().norm() > c.mu * r.z() * (1.0 + 1e-9) + slack) {
        next = ContactStatus::slide;    // outside the cone
        slide_dir[i] << c.mu * r.head<2>().normalized(), 1.0;
      } else if (status[i] == ContactStatus::slide && unew[i].head<2>().dot(slide_dir[i].head<2>()) > 0.0) {
        next = ContactStatus::stick;    // friction would drive it
      }
      if (next != status[i]) consistent = false, status[i] = next;
    }
    if (!consistent) continue;
    for (int i = 0; i < m; i++) {
      SolverContact &c = points[g.points[i]];
      c.r = rnew[i];
      c.status = status[i];
      u[i] = unew[i];
      u[i].z() -= c.shift;
    }
    return;
  }
}

void ContactGroups::build(const std::vector<SolverContact> &points, const std::vector<int> &swept,
                          const std::vector<SolverBody> &bodies, const BodyBlocks *blocks)
{
  const BodyBlocks &bb = blocks ? *blocks : no_blocks();
  const long long nbodies = (long long) bodies.size();
  // a body's unit: its block, or itself
  auto unit = [&](int body) -> long long {
    const int b = bb.block_of(body);
    return b >= 0 ? b : bb.nblocks() + (long long) body;
  };
  groups.clear();
  group.assign(points.size(), -1);
  std::unordered_map<long long, int> index;
  for (int k : swept) {
    long long x = unit(points[k].a), y = unit(points[k].b);
    if (x > y) std::swap(x, y);
    const long long key = x * (nbodies + bb.nblocks() + 1) + y;
    auto it = index.find(key);
    if (it == index.end()) it = index.emplace(key, int(groups.size())).first, groups.emplace_back();
    group[k] = it->second;
    groups[it->second].points.push_back(k);
  }
  for (Group &g : groups) {
    const int m = int(g.points.size());
    if (m == 1) continue;    // a single point uses its own W
    g.direct = m <= MAX_DIRECT;
    for (int k : g.points) g.direct = g.direct && points[k].law == SolverContact::COULOMB;
    g.W.resize(std::size_t(m) * m);
    for (int i = 0; i < m; i++)
      for (int j = i; j < m; j++) {
        const Mat3 w = bb.coupling(points[g.points[i]], points[g.points[j]], bodies);
        g.W[i * m + j] = w;
        g.W[j * m + i] = w.transpose();
      }
  }
}

void ContactGroups::order(const std::vector<int> &point_order, std::vector<int> &group_order) const
{
  std::vector<char> seen(groups.size(), 0);
  group_order.clear();
  for (int k : point_order) {
    const int g = group[k];
    if (g >= 0 && !seen[g]) seen[g] = 1, group_order.push_back(g);
  }
}

QuadSums ContactGroups::sweep(std::vector<SolverContact> &points, const std::vector<int> &group_order,
                              std::vector<SolverBody> &bodies, double relax, const BodyBlocks *blocks, int inner,
                              double inner_tol, bool measured)
{
  QuadSums q;
  QuadSums *qp = measured ? &q : nullptr;
  std::vector<Vec3> &u = scratch.u, &r0 = scratch.r0;
  // the hints of bcm::sweep, for each group's first point
  const std::size_t ng = group_order.size(), ahead = prefetch_distance(blocks);
  const auto first_point = [&](std::size_t j) -> const SolverContact & { return points[groups[group_order[j]].points[0]]; };
  for (std::size_t k = 0; k < ng; k++) {
    prefetch_upcoming(k, ng, ahead, first_point, bodies, blocks);
    const Group &g = groups[group_order[k]];
    const int m = int(g.points.size());
    if (m == 1) {
      update_point(points[g.points[0]], bodies, relax, blocks, qp);
      continue;
    }
    // u: the points' relative velocities, kept up to date through the coupling
    u.resize(m), r0.resize(m);
    for (int i = 0; i < m; i++) {
      u[i] = relative_velocity(points[g.points[i]], bodies);
      r0[i] = points[g.points[i]].r;
    }
    for (int it = 0; it < std::max(inner, 1); it++) {
      if (g.direct && it == 1) active_set_step(g, points);
      double change = 0.0, size = 0.0;
      for (int i = 0; i < m; i++) {
        SolverContact &c = points[g.points[i]];
        Vec3 r = solve_point(c, u[i] - c.W * c.r);
        if (relax != 1.0) r = relax * r + (1.0 - relax) * c.r;
        const Vec3 dr = r - c.r;
        c.r = r;
        if (dr.squaredNorm() == 0.0) continue;
        for (int j = 0; j < m; j++) u[j] += g.W[j * m + i] * dr;
        change += (c.W * dr).squaredNorm();
        size += (c.W * r).squaredNorm();
      }
      if (change <= inner_tol * inner_tol * size) break;
    }
    for (int i = 0; i < m; i++) {
      const SolverContact &c = points[g.points[i]];
      if (qp) add_point_update(*qp, c, r0[i]);
      apply_point_impulse(c, c.r - r0[i], bodies, blocks);
    }
  }
  return q;
}

}    // namespace bcm
