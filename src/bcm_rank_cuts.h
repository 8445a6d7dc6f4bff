/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The cuts between the ranks' sub-domains, kept in fix bcm/nscd's restart data. LAMMPS starts
// a restarted run on a regular grid, but the Gauss-Seidel phases of a step depend on which
// rank owns which cell (doc/Howto_bcm.rst, "Parallel scheme"): after fix balance has moved
// the cuts, a run goes on identically only on the cuts it had.

#ifndef LMP_BCM_RANK_CUTS_H
#define LMP_BCM_RANK_CUTS_H

#include "pointers.h"

#include <vector>

namespace LAMMPS_NS {

class BCMRankCuts : protected Pointers {
 public:
  explicit BCMRankCuts(class LAMMPS *);

  // the present layout, grid and cuts, appended to buf
  void pack(std::vector<double> &buf) const;
  // those of a restart file, to be put back by apply(); returns the doubles read
  int unpack(const double *d);
  // whether cuts from a restart file wait to be put back
  bool pending() const { return layout >= 0; }
  // whether apply() will move LAMMPS's cuts: a brick layout on this run's grid of ranks
  bool restorable() const;
  // puts the restart file's cuts back and moves the atoms to their owners, once; a restart
  // written on another processor grid or with a tiled layout keeps LAMMPS's regular grid
  void apply(const char *fix_id);

 private:
  int layout;                  // Comm::LAYOUT_* of the file, -1 = nothing pending
  int procgrid[3];
  std::vector<double> xsplit, ysplit, zsplit;
};

}    // namespace LAMMPS_NS

#endif
