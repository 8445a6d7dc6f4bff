/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "bcm_rank_cuts.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "irregular.h"

#include <algorithm>

using namespace LAMMPS_NS;

BCMRankCuts::BCMRankCuts(LAMMPS *lmp) : Pointers(lmp), layout(-1), procgrid{0, 0, 0} {}

void BCMRankCuts::pack(std::vector<double> &buf) const
{
  buf.push_back(double(comm->layout));
  for (int d = 0; d < 3; d++) buf.push_back(double(comm->procgrid[d]));
  const double *split[3] = {comm->xsplit, comm->ysplit, comm->zsplit};
  // a tiled layout has no grid of cuts: only its name is kept
  if (comm->layout == Comm::LAYOUT_TILED) return;
  for (int d = 0; d < 3; d++) buf.insert(buf.end(), split[d], split[d] + comm->procgrid[d] + 1);
}

int BCMRankCuts::unpack(const double *d)
{
  layout = int(d[0]);
  for (int k = 0; k < 3; k++) procgrid[k] = int(d[1 + k]);
  int n = 4;
  if (layout == Comm::LAYOUT_TILED) return n;
  std::vector<double> *split[3] = {&xsplit, &ysplit, &zsplit};
  for (int k = 0; k < 3; k++) {
    split[k]->assign(d + n, d + n + procgrid[k] + 1);
    n += procgrid[k] + 1;
  }
  return n;
}

bool BCMRankCuts::restorable() const
{
  return layout == Comm::LAYOUT_NONUNIFORM && comm->layout != Comm::LAYOUT_TILED &&
      procgrid[0] == comm->procgrid[0] && procgrid[1] == comm->procgrid[1] && procgrid[2] == comm->procgrid[2];
}

void BCMRankCuts::apply(const char *fix_id)
{
  if (!pending()) return;
  if (layout == Comm::LAYOUT_TILED && comm->me == 0)
    error->warning(FLERR, "Fix {}: the restart file's tiled (rcb) sub-domains are not restored; the run goes on "
                   "on a regular grid, within the solver's tolerance of the uninterrupted one", fix_id);
  else if (layout == Comm::LAYOUT_NONUNIFORM && !restorable() && comm->me == 0)
    utils::logmesg(lmp, "Fix {}: the restart file's cuts are for a {}x{}x{} grid of ranks, this run has {}x{}x{}: "
                   "not restored\n", fix_id, procgrid[0], procgrid[1], procgrid[2], comm->procgrid[0],
                   comm->procgrid[1], comm->procgrid[2]);
  const bool restore = restorable();
  layout = -1;
  if (!restore) return;    // also a file written on LAMMPS's own regular grid
  double *split[3] = {comm->xsplit, comm->ysplit, comm->zsplit};
  const std::vector<double> *saved[3] = {&xsplit, &ysplit, &zsplit};
  for (int d = 0; d < 3; d++) std::copy(saved[d]->begin(), saved[d]->end(), split[d]);
  comm->layout = Comm::LAYOUT_NONUNIFORM;

  // as fix balance does after moving the cuts: atoms in the box, then to their new owners
  if (domain->triclinic) domain->x2lamda(atom->nlocal);
  domain->pbc();
  domain->reset_box();
  if (domain->triclinic) {
    domain->lamda2x(atom->nlocal);
    domain->set_lamda_box();
  }
  domain->set_local_box();
  if (domain->triclinic) domain->x2lamda(atom->nlocal);
  Irregular irregular(lmp);
  if (irregular.migrate_check()) irregular.migrate_atoms(1);
  if (domain->triclinic) domain->lamda2x(atom->nlocal);
  if (comm->me == 0) utils::logmesg(lmp, "Fix {}: the ranks' cuts of the restart file restored\n", fix_id);
}
