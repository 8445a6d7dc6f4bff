/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The contact history of fix bcm/nscd (internal fix).

#include "fix_bcm_contact_history.h"

#include "atom.h"
#include "error.h"

#include <algorithm>

using namespace LAMMPS_NS;
using bcm::Vec3;

FixBCMContactHistory::FixBCMContactHistory(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "Illegal internal fix {} command", style);
  restart_peratom = 1;
  maxexchange_dynamic = 1;
  maxexchange = 1;
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  grow_arrays(atom->nmax);
}

FixBCMContactHistory::~FixBCMContactHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

Vec3 FixBCMContactHistory::find(int i, tagint partner, const Vec3 &body_point, double max_d2) const
{
  const auto &hist = history[i];
  Vec3 f = Vec3::Zero();
  double best = max_d2;
  for (std::size_t e = 0; e + NHIST <= hist.size(); e += NHIST) {
    if (tagint(hist[e]) != partner) continue;
    const double d2 = (Vec3(hist[e + 1], hist[e + 2], hist[e + 3]) - body_point).squaredNorm();
    if (d2 < best) best = d2, f = Vec3(hist[e + 4], hist[e + 5], hist[e + 6]);
  }
  return f;
}

void FixBCMContactHistory::clear()
{
  for (int i = 0; i < atom->nlocal; i++) history[i].clear();
  maxexchange = 1;
}

void FixBCMContactHistory::add(int i, tagint partner, const Vec3 &bp, const Vec3 &f)
{
  auto &hist = history[i];
  hist.insert(hist.end(), {double(partner), bp.x(), bp.y(), bp.z(), f.x(), f.y(), f.z()});
  maxexchange = std::max(maxexchange, int(hist.size()) + 1);
}

void FixBCMContactHistory::grow_arrays(int nmax)
{
  history.resize(nmax);
}

void FixBCMContactHistory::copy_arrays(int i, int j, int)
{
  history[j] = history[i];
}

int FixBCMContactHistory::pack_exchange(int i, double *buf)
{
  buf[0] = double(history[i].size());
  std::copy(history[i].begin(), history[i].end(), buf + 1);
  return int(history[i].size()) + 1;
}

int FixBCMContactHistory::unpack_exchange(int nlocal, double *buf)
{
  const int n = int(buf[0]);
  history[nlocal].assign(buf + 1, buf + 1 + n);
  return n + 1;
}

int FixBCMContactHistory::pack_restart(int i, double *buf)
{
  // first value: the count of values including itself (LAMMPS convention)
  buf[0] = double(history[i].size() + 1);
  std::copy(history[i].begin(), history[i].end(), buf + 1);
  return int(history[i].size()) + 1;
}

void FixBCMContactHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m]) - 1;
  history[nlocal].assign(&extra[nlocal][m + 1], &extra[nlocal][m + 1] + n);
}

int FixBCMContactHistory::size_restart(int i)
{
  return int(history[i].size()) + 1;
}

int FixBCMContactHistory::maxsize_restart()
{
  int n = 1;
  for (int i = 0; i < atom->nlocal; i++) n = std::max(n, int(history[i].size()) + 1);
  int all;
  MPI_Allreduce(&n, &all, 1, MPI_INT, MPI_MAX, world);
  return all;
}

double FixBCMContactHistory::memory_usage()
{
  double bytes = 0.0;
  for (const auto &h : history) bytes += double(h.capacity() * sizeof(double));
  return bytes;
}
