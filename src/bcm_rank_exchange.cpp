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

void BCMRankExchange::attach(std::vector<bcm::SolverBody> *b, const std::vector<Mat3> *im,
                             const std::vector<Mat3> *ii)
{
  bodies = b, inv_mass = im, inv_inertia = ii;
  const std::size_t nall = lmp->atom->nlocal + lmp->atom->nghost;
  mult.assign(nall, 0.0);
  users.assign(nall, 0.0);
  vstart.assign(bodies->size(), Vec3::Zero());
  wstart.assign(bodies->size(), Vec3::Zero());
  dv.assign(nall, Vec3::Zero());
  dw.assign(nall, Vec3::Zero());
  in_block.assign(nall, 0);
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
  for (int i = 0; i < nall; i++) users[i] = i < nlocal ? 0.0 : mult[i];
  mode = MULTIPLICITY;
  lmp->comm->reverse_comm(fix);
  for (int i = 0; i < nlocal; i++) mult[i] += users[i];
  lmp->comm->forward_comm(fix);
  const std::vector<double> wall_mult = walls.multiplicity(contacts, nall);
  auto &b = *bodies;
  for (int i = 0; i < int(b.size()); i++) {
    const double m = i < nall ? std::max(1.0, mult[i]) : std::max(1.0, wall_mult[i - nall]);
    b[i].inv_mass = m * (*inv_mass)[i];
    b[i].inv_inertia = m * (*inv_inertia)[i];
  }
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
      continue;
    }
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
      continue;
    }
    for (int d = 0; d < 3; d++) (*bodies)[i].v[d] = buf[m++];
    for (int d = 0; d < 3; d++) (*bodies)[i].w[d] = buf[m++];
  }
}

int BCMRankExchange::pack_reverse(int n, int first, double *buf) const
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (mode == MULTIPLICITY) {
      buf[m++] = users[i];
      continue;
    }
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
    if (mode == MULTIPLICITY) {
      users[j] += buf[m++];
      continue;
    }
    for (int d = 0; d < 3; d++) dv[j][d] += buf[m++];
    for (int d = 0; d < 3; d++) dw[j][d] += buf[m++];
  }
}
