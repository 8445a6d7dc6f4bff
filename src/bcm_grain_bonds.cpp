/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The intact bonds of the blocks a rank holds, complete on every rank that needs them.

#include "bcm_grain_bonds.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "lammps.h"

#include "core/union_find.h"

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace LAMMPS_NS;

BCMGrainBonds::BCMGrainBonds(LAMMPS *lmp_, Fix *fix_) : lmp(lmp_), fix(fix_), active(false) {}

int BCMGrainBonds::comm_size() const
{
  return 2 + 2 * lmp->atom->bond_per_atom;
}

int BCMGrainBonds::pack_forward(int n, int *list, double *buf) const
{
  const Atom *atom = lmp->atom;
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    if (j < atom->nlocal) {
      buf[m++] = atom->nspecial[j][0];
      int stored = 0;
      for (int q = 0; q < atom->num_bond[j]; q++) stored += atom->bond_type[j][q] > 0;
      buf[m++] = stored;
      for (int q = 0; q < atom->num_bond[j]; q++)
        if (atom->bond_type[j][q] > 0) buf[m++] = double(atom->bond_atom[j][q]), buf[m++] = atom->bond_type[j][q];
    } else {
      const int g = j - atom->nlocal;
      buf[m++] = ghost_nbonds[g];
      buf[m++] = double(ghost_stored[g].size());
      for (const auto &[t, type] : ghost_stored[g]) buf[m++] = double(t), buf[m++] = type;
    }
  }
  return m;
}

void BCMGrainBonds::unpack_forward(int n, int first, double *buf)
{
  const int nlocal = lmp->atom->nlocal;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    const int g = i - nlocal;
    ghost_nbonds[g] = int(buf[m++]);
    const int stored = int(buf[m++]);
    ghost_stored[g].clear();
    for (int q = 0; q < stored; q++, m += 2) ghost_stored[g].emplace_back(tagint(buf[m]), int(buf[m + 1]));
  }
}

std::vector<BCMGrainBonds::Bond> BCMGrainBonds::held(const std::vector<char> &used)
{
  Atom *atom = lmp->atom;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  ghost_nbonds.assign(atom->nghost, 0);
  ghost_stored.assign(atom->nghost, {});
  active = true;
  lmp->comm->forward_comm(fix);
  active = false;

  // every intact bond whose storing cell is here, once (a ghost's other images are skipped)
  std::vector<Bond> known;
  std::vector<int> degree(nall, 0), parent(nall);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> incomplete(nall, 0);
  auto add = [&](int i, tagint t, int type) {
    const int j0 = atom->map(t);
    if (j0 < 0) {
      incomplete[i] = 1;
      return;
    }
    const int j = lmp->domain->closest_image(i, j0);
    known.push_back({tag[i] < tag[j] ? i : j, tag[i] < tag[j] ? j : i, type, i < nlocal});
    degree[i]++, degree[j]++;
    parent[bcm::find_root(parent, j)] = bcm::find_root(parent, i);
  };
  for (int i = 0; i < nall; i++) {
    if (atom->body[i] < 0) continue;
    if (i < nlocal) {
      for (int q = 0; q < atom->num_bond[i]; q++)
        if (atom->bond_type[i][q] > 0) add(i, atom->bond_atom[i][q], atom->bond_type[i][q]);
    } else if (atom->map(tag[i]) == i) {
      for (const auto &[t, type] : ghost_stored[i - nlocal]) add(i, t, type);
    }
  }
  // a block is complete when each of its cells has all its intact bonds here; it is held when
  // it has an owned or a used cell
  std::vector<char> held_root(nall, 0), incomplete_root(nall, 0);
  for (int i = 0; i < nall; i++) {
    const int r = bcm::find_root(parent, i);
    const int nbonds = i < nlocal ? atom->nspecial[i][0] : ghost_nbonds[i - nlocal];
    if (atom->map(tag[i]) == i && (incomplete[i] || degree[i] != nbonds)) incomplete_root[r] = 1;
    if (i < nlocal || used[i]) held_root[r] = 1;
  }
  for (int i = 0; i < nall; i++) {
    const int r = bcm::find_root(parent, i);
    if (held_root[r] && incomplete_root[r])
      lmp->error->one(FLERR,
                      "Fix bcm/nscd: the bonded cells of cell {} are not all within the ghost cutoff of rank {}; "
                      "raise it with comm_modify cutoff",
                      tag[i], lmp->comm->me);
  }
  std::vector<Bond> mine;
  for (const Bond &b : known)
    if (held_root[bcm::find_root(parent, b.a)]) mine.push_back(b);
  return mine;
}

double BCMGrainBonds::largest_grain() const
{
  const Atom *atom = lmp->atom;
  if (!atom->molecule) return 0.0;
  tagint nmol = 0, nmol_all;
  for (int i = 0; i < atom->nlocal; i++) nmol = std::max(nmol, atom->molecule[i]);
  MPI_Allreduce(&nmol, &nmol_all, 1, MPI_LMP_TAGINT, MPI_MAX, lmp->world);
  // per grain: the largest coordinates and the largest negated ones of its bonded cells
  std::vector<double> box(6 * (nmol_all + 1), -1e300), all(box.size());
  for (int i = 0; i < atom->nlocal; i++) {
    if (atom->body[i] < 0 || atom->nspecial[i][0] == 0 || atom->molecule[i] <= 0) continue;
    double *b = &box[6 * atom->molecule[i]];
    for (int d = 0; d < 3; d++) b[d] = std::max(b[d], atom->x[i][d]), b[3 + d] = std::max(b[3 + d], -atom->x[i][d]);
  }
  MPI_Allreduce(box.data(), all.data(), int(box.size()), MPI_DOUBLE, MPI_MAX, lmp->world);
  double largest = 0.0;
  for (tagint m = 1; m <= nmol_all; m++) {
    const double *b = &all[6 * m];
    if (b[0] < -1e299) continue;
    largest = std::max(largest, std::sqrt(std::pow(b[0] + b[3], 2) + std::pow(b[1] + b[4], 2) + std::pow(b[2] + b[5], 2)));
  }
  return largest;
}
