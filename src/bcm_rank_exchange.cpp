/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The coupling of the Gauss-Seidel sweeps of fix bcm/nscd between MPI ranks.

#include "bcm_rank_exchange.h"

#include "atom.h"
#include "bcm_walls.h"
#include "comm.h"
#include "fix.h"
#include "lammps.h"

#include "core/body_blocks.h"

#include <algorithm>

using namespace LAMMPS_NS;
using bcm::Mat3;
using bcm::Vec3;

BCMRankExchange::BCMRankExchange(LAMMPS *lmp_, Fix *fix_, BCMWalls &walls_) :
    lmp(lmp_), fix(fix_), walls(walls_), bodies(nullptr), inv_mass(nullptr), inv_inertia(nullptr), mode(VELOCITY)
{
}

// the colours of ranks: the parities of a rank's place in the grid of ranks along the dimensions
// the grid divides, so that ranks side by side, edge to edge or corner to corner differ (a tiled
// layout has no grid: one colour, and the steps whose ranks share cells are Jacobi)
static void rank_colors(const Comm *comm, int &ncolors, int &color)
{
  ncolors = 1, color = 0;
  if (comm->layout == Comm::LAYOUT_TILED) return;
  for (int d = 0; d < 3; d++)
    if (comm->procgrid[d] > 1) {
      color += (comm->myloc[d] % 2) * ncolors;
      ncolors *= 2;
    }
}

void BCMRankExchange::attach(std::vector<bcm::SolverBody> *b, const std::vector<Mat3> *im,
                             const std::vector<Mat3> *ii)
{
  bodies = b, inv_mass = im, inv_inertia = ii;
  const std::size_t nall = lmp->atom->nlocal + lmp->atom->nghost;
  rank_colors(lmp->comm, ncolors, rank_color);
  mult.assign(nall, 0.0);
  users.assign(nall * ncolors, 0.0);
  vstart.assign(bodies->size(), Vec3::Zero());
  wstart.assign(bodies->size(), Vec3::Zero());
  dv.assign(nall, Vec3::Zero());
  dw.assign(nall, Vec3::Zero());
  in_block.assign(nall, 0);
  remote.assign(nall, 0.0);
  remote_only = false;
  alone = lmp->comm->nprocs == 1 && lmp->atom->nghost == 0;
}

void BCMRankExchange::set_blocks(const bcm::BodyBlocks &blocks)
{
  for (std::size_t i = 0; i < in_block.size(); i++) in_block[i] = blocks.block_of(int(i)) >= 0;
}

void BCMRankExchange::share_velocities()
{
  mode = VELOCITY;
  lmp->comm->forward_comm(fix);
}

void BCMRankExchange::split_masses(const std::vector<bcm::SolverContact> &contacts)
{
  const int nlocal = lmp->atom->nlocal, nall = nlocal + lmp->atom->nghost;
  for (const auto &c : contacts) {
    if (c.a < nall) mult[c.a] = 1.0;
    mult[c.b] = 1.0;
  }
  // the copies touching each cell, per colour of their ranks, summed at the owner
  for (int i = 0; i < nall; i++) users[std::size_t(i) * ncolors + rank_color] = mult[i];
  mode = USERS;
  lmp->comm->reverse_comm(fix);
  // Gauss-Seidel needs every cell touched by one copy of each colour at most
  int clash = 0, clash_any = 0;
  for (int i = 0; i < nlocal; i++) {
    const double own_copy = mult[i];
    mult[i] = 0.0;
    for (int k = 0; k < ncolors; k++) {
      const double u = users[std::size_t(i) * ncolors + k];
      mult[i] += u;
      clash |= u > 1.0;
    }
    remote[i] = mult[i] > own_copy ? 1.0 : 0.0;
  }
  mode = MULTIPLICITY;
  lmp->comm->forward_comm(fix);
  remote_only = true;
  MPI_Allreduce(&clash, &clash_any, 1, MPI_INT, MPI_MAX, lmp->world);
  gs_step = gauss_seidel_wanted && !alone && !clash_any;
  nphases = gs_step ? ncolors : 1;
  own = gs_step ? rank_color : 0;

  const std::vector<double> wall_mult = walls.multiplicity(contacts, nall);
  auto &b = *bodies;
  for (int i = 0; i < int(b.size()); i++) {
    const double m = i < nall ? (gs_step ? 1.0 : std::max(1.0, mult[i])) : std::max(1.0, wall_mult[i - nall]);
    b[i].inv_mass = m * (*inv_mass)[i];
    b[i].inv_inertia = m * (*inv_inertia)[i];
  }
}

bool BCMRankExchange::shared(const bcm::SolverContact &c) const
{
  const int nall = int(mult.size());
  return (c.a < nall && mult[c.a] > 1.0) || mult[c.b] > 1.0;
}

void BCMRankExchange::begin_sweep(std::vector<bcm::SolverBody> &b)
{
  // alone, only the stress walls' impulses of the sweep are needed (BCMWalls::sum_impulses)
  const std::size_t first = alone ? lmp->atom->nlocal : 0;
  for (std::size_t i = first; i < b.size(); i++) {
    vstart[i] = b[i].v;
    wstart[i] = b[i].w;
    b[i].dp.setZero();
    b[i].dl.setZero();
  }
}

// Jacobi between ranks: the impulses applied to the ghost copies of a rigid cell go back to the
// owner, which adds them all with the true inverse mass; a cell of a block sends its velocity
// change instead, and the owner takes the mean over the copies (a copy has 1/k of the mass and
// of the block's stiffness: the mean is the response of the whole block to all ranks'
// impulses). Ghosts get the result.
void BCMRankExchange::end_sweep(std::vector<bcm::SolverBody> &b)
{
  const int nlocal = lmp->atom->nlocal, nall = nlocal + lmp->atom->nghost;
  if (alone) {    // every cell's velocity is already the sweep's Gauss-Seidel result
    walls.sum_impulses(nall, b, *inv_mass);
    return;
  }
  if (gauss_seidel()) {
    add_changes(b);
    return;
  }
  for (int i = 0; i < nall; i++) {
    if (in_block[i]) dv[i] = b[i].v - vstart[i], dw[i] = b[i].w - wstart[i];
    else dv[i] = b[i].dp, dw[i] = b[i].dl;
  }
  mode = CHANGE;
  lmp->comm->reverse_comm(fix);
  for (int i = 0; i < nlocal; i++) {
    if (mult[i] == 0.0) continue;    // in no contact anywhere
    if (in_block[i]) {
      b[i].v = vstart[i] + dv[i] / mult[i];
      b[i].w = wstart[i] + dw[i] / mult[i];
    } else {
      b[i].v = vstart[i] + (*inv_mass)[i] * dv[i];
      b[i].w = wstart[i] + (*inv_inertia)[i] * dw[i];
    }
  }
  share_velocities();
  walls.sum_impulses(nall, b, *inv_mass);
}

// Gauss-Seidel between ranks: in a phase at most one copy of a cell has moved it (the colours
// separate the ranks sharing it), so the sum of the copies' changes is that copy's
void BCMRankExchange::add_changes(std::vector<bcm::SolverBody> &b)
{
  const int nlocal = lmp->atom->nlocal, nall = nlocal + lmp->atom->nghost;
  for (int i = 0; i < nall; i++) dv[i] = b[i].v - vstart[i], dw[i] = b[i].w - wstart[i];
  mode = CHANGE;
  lmp->comm->reverse_comm(fix);
  for (int i = 0; i < nlocal; i++) {
    if (mult[i] == 0.0) continue;
    b[i].v = vstart[i] + dv[i];
    b[i].w = wstart[i] + dw[i];
  }
  share_velocities();
  walls.sum_impulses(nall, b, *inv_mass);
}

void BCMRankExchange::end_phase(std::vector<bcm::SolverBody> &b)
{
  add_changes(b);
  begin_sweep(b);
}

// every rank holding a block has settled its copy the same way, and the owner of each of its
// cells holds it: the owners' velocities are the ones to go on from
void BCMRankExchange::settled(std::vector<bcm::SolverBody> &b)
{
  if (!gauss_seidel()) return;
  share_velocities();
  begin_sweep(b);
}

void BCMRankExchange::sum(double *values, int n)
{
  std::vector<double> in(values, values + n);
  MPI_Allreduce(in.data(), values, n, MPI_DOUBLE, MPI_SUM, lmp->world);
}

int BCMRankExchange::pack_forward(int n, int *list, double *buf) const
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    if (mode == MULTIPLICITY) {
      buf[m++] = mult[j];
      buf[m++] = remote[j];
      continue;
    }
    if (remote_only && remote[j] == 0.0) continue;
    for (int d = 0; d < 3; d++) buf[m++] = (*bodies)[j].v[d];
    for (int d = 0; d < 3; d++) buf[m++] = (*bodies)[j].w[d];
  }
  return m;
}

void BCMRankExchange::unpack_forward(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (mode == MULTIPLICITY) {
      mult[i] = buf[m++];
      remote[i] = buf[m++];
      continue;
    }
    if (remote_only && remote[i] == 0.0) continue;
    for (int d = 0; d < 3; d++) (*bodies)[i].v[d] = buf[m++];
    for (int d = 0; d < 3; d++) (*bodies)[i].w[d] = buf[m++];
  }
}

int BCMRankExchange::pack_reverse(int n, int first, double *buf) const
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (mode == USERS) {
      for (int k = 0; k < ncolors; k++) buf[m++] = users[std::size_t(i) * ncolors + k];
      continue;
    }
    if (remote_only && remote[i] == 0.0) continue;    // (no point moved this copy)
    for (int d = 0; d < 3; d++) buf[m++] = dv[i][d];
    for (int d = 0; d < 3; d++) buf[m++] = dw[i][d];
  }
  return m;
}

void BCMRankExchange::unpack_reverse(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    if (mode == USERS) {
      for (int q = 0; q < ncolors; q++) users[std::size_t(j) * ncolors + q] += buf[m++];
      continue;
    }
    if (remote_only && remote[j] == 0.0) continue;
    for (int d = 0; d < 3; d++) dv[j][d] += buf[m++];
    for (int d = 0; d < 3; d++) dw[j][d] += buf[m++];
  }
}
