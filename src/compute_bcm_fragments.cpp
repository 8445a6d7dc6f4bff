/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "compute_bcm_fragments.h"

#include "atom.h"
#include "bcm_allgather.h"
#include "body_bcm_cell.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "core/breakage.h"

#include <algorithm>
#include <map>

using namespace LAMMPS_NS;

ComputeBCMFragments::ComputeBCMFragments(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), alpha(2.6), nmax(0), fragment_id(nullptr)
{
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute bcm/fragments " + key, error);
    if (key == "alpha") {
      alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(alpha < 3.0)) error->all(FLERR, "Compute bcm/fragments alpha must be below 3, got {}", alpha);
    } else {
      error->all(FLERR, "Unknown compute bcm/fragments keyword {}", key);
    }
  }
  vector_flag = 1;
  size_vector = 6;
  extvector = 0;
  vector = new double[size_vector];
  peratom_flag = 1;
  size_peratom_cols = 0;
  local_flag = 1;
  size_local_cols = 4;
  size_local_rows = 0;
}

ComputeBCMFragments::~ComputeBCMFragments()
{
  delete[] vector;
  memory->destroy(fragment_id);
  memory->destroy(array_local);
}

void ComputeBCMFragments::init()
{
  if (!BodyBCMCell::of(atom)) error->all(FLERR, "Compute bcm/fragments requires atom style body bcm/cell");
  if (!atom->molecule_flag) error->all(FLERR, "Compute bcm/fragments requires molecule (grain) IDs");
  if (atom->natoms > (bigint(1) << 53)) error->all(FLERR, "Compute bcm/fragments: too many atoms");
}

void ComputeBCMFragments::label()
{
  const BodyBCMCell *cells = BodyBCMCell::of(atom);
  // every cell of the group (ID, grain, volume) and every intact bond from it, on all ranks
  std::vector<double> mine, links;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    mine.insert(mine.end(), {double(atom->tag[i]), double(atom->molecule[i]), cells->volume(atom->body[i])});
    if (atom->num_bond)
      for (int k = 0; k < atom->num_bond[i]; k++)
        if (atom->bond_type[i][k] > 0) links.insert(links.end(), {double(atom->tag[i]), double(atom->bond_atom[i][k])});
  }
  const std::vector<double> all = bcm_allgather(mine, world), all_links = bcm_allgather(links, world);
  const int n = int(all.size() / 3);
  std::vector<int> by_tag(n);
  for (int k = 0; k < n; k++) by_tag[k] = k;
  std::sort(by_tag.begin(), by_tag.end(), [&](int x, int y) { return all[3 * x] < all[3 * y]; });
  std::vector<double> tags(n);
  for (int k = 0; k < n; k++) tags[k] = all[3 * by_tag[k]];
  auto index = [&](double tag) {
    const auto it = std::lower_bound(tags.begin(), tags.end(), tag);
    return it != tags.end() && *it == tag ? int(it - tags.begin()) : -1;
  };
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t m = 0; m + 1 < all_links.size(); m += 2) {
    const int x = index(all_links[m]), y = index(all_links[m + 1]);
    if (x >= 0 && y >= 0) pairs.emplace_back(x, y);
  }
  std::vector<int> fragment;
  const int nfrag = bcm::label_fragments(n, pairs, fragment);

  // fragments (in the order of their lowest ID) and grains: volume, cells, lowest ID, grain
  std::vector<double> fvol(nfrag, 0.0), fgrain(nfrag, 0.0), ffirst(nfrag, 0.0);
  std::vector<int> fcells(nfrag, 0);
  std::map<tagint, double> gvol;
  double smallest = 0.0, solid = 0.0;
  for (int k = 0; k < n; k++) {
    const double *c = &all[3 * by_tag[k]];
    const int f = fragment[k];
    if (fcells[f]++ == 0) ffirst[f] = c[0], fgrain[f] = c[1];
    fvol[f] += c[2];
    gvol[tagint(c[1])] += c[2];
    smallest = k == 0 ? c[2] : std::min(smallest, c[2]);
    solid += c[2];
  }
  std::vector<std::pair<double, double>> frags, grains;
  for (int f = 0; f < nfrag; f++) frags.emplace_back(bcm::equivalent_diameter(fvol[f]), fvol[f]);
  double d_max = 0.0;
  for (const auto &g : gvol) {
    grains.emplace_back(bcm::equivalent_diameter(g.second), g.second);
    d_max = std::max(d_max, grains.back().first);
  }
  const double d_min = n > 0 ? bcm::equivalent_diameter(smallest) : 0.0;
  vector[0] = nfrag;
  vector[1] = double(gvol.size());
  vector[2] = n > 0 && d_max > d_min ? bcm::breakage_index(frags, grains, d_min, d_max, alpha) : 0.0;
  vector[3] = solid;
  vector[4] = d_min;
  vector[5] = d_max;

  // per atom: the fragment's lowest ID; local rows: the fragments whose lowest cell is owned here
  if (atom->nmax > nmax) {
    memory->destroy(fragment_id);
    nmax = atom->nmax;
    memory->create(fragment_id, nmax, "bcm/fragments:fragment_id");
    vector_atom = fragment_id;
  }
  rows.clear();
  for (int i = 0; i < atom->nlocal; i++) {
    fragment_id[i] = 0.0;
    const int k = (atom->mask[i] & groupbit) && atom->body[i] >= 0 ? index(double(atom->tag[i])) : -1;
    if (k < 0) continue;
    const int f = fragment[k];
    fragment_id[i] = ffirst[f];
    if (ffirst[f] == double(atom->tag[i])) rows.insert(rows.end(), {frags[f].first, fvol[f], fgrain[f], double(fcells[f])});
  }
}

void ComputeBCMFragments::compute_vector()
{
  invoked_vector = update->ntimestep;
  label();
}

void ComputeBCMFragments::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  label();
}

void ComputeBCMFragments::compute_local()
{
  invoked_local = update->ntimestep;
  label();
  size_local_rows = int(rows.size() / 4);
  memory->destroy(array_local);
  memory->create(array_local, std::max(size_local_rows, 1), 4, "bcm/fragments:array_local");
  for (int r = 0; r < size_local_rows; r++)
    for (int c = 0; c < 4; c++) array_local[r][c] = rows[4 * r + c];
}

double ComputeBCMFragments::memory_usage()
{
  return double(nmax) * sizeof(double) + double(rows.capacity()) * sizeof(double);
}
