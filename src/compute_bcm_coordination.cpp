/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "compute_bcm_coordination.h"

#include "atom.h"
#include "bcm_allgather.h"
#include "error.h"
#include "fix_bcm_nscd.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <set>
#include <utility>

using namespace LAMMPS_NS;

ComputeBCMCoordination::ComputeBCMCoordination(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), fix(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "Illegal compute bcm/coordination command: expected compute ID group bcm/coordination");
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  vector = new double[size_vector];
}

ComputeBCMCoordination::~ComputeBCMCoordination()
{
  delete[] vector;
}

void ComputeBCMCoordination::init()
{
  if (!atom->molecule_flag) error->all(FLERR, "Compute bcm/coordination requires molecule (grain) IDs");
  const auto fixes = modify->get_fix_by_style("^bcm/nscd$");
  if (fixes.empty()) error->all(FLERR, "Compute bcm/coordination requires fix bcm/nscd");
  if (fixes.size() > 1) error->all(FLERR, "Compute bcm/coordination: more than one fix bcm/nscd");
  fix = dynamic_cast<FixBCMNSCD *>(fixes.front());
  fix->request_touching_grains();
}

void ComputeBCMCoordination::compute_vector()
{
  invoked_vector = update->ntimestep;
  // the grains of the group's cells, and the pairs of grains each rank's points press together
  std::vector<double> mine, pairs;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) mine.push_back(double(atom->molecule[i]));
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  for (const auto &p : fix->touching_grains()) pairs.insert(pairs.end(), {double(p.first), double(p.second)});
  const std::vector<double> all = bcm_allgather(mine, world), all_pairs = bcm_allgather(pairs, world);
  const std::set<double> grains(all.begin(), all.end());
  std::set<std::pair<double, double>> touching;
  for (std::size_t m = 0; m + 1 < all_pairs.size(); m += 2)
    if (grains.count(all_pairs[m]) && grains.count(all_pairs[m + 1]))
      touching.emplace(all_pairs[m], all_pairs[m + 1]);
  std::set<double> touched;
  for (const auto &p : touching) touched.insert(p.first), touched.insert(p.second);
  const double n = double(grains.size());
  vector[0] = n;
  vector[1] = double(touching.size());
  vector[2] = n > 0 ? 2.0 * double(touching.size()) / n : 0.0;
  vector[3] = n - double(touched.size());
}
