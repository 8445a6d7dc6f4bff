/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The contact history of fix bcm/nscd, an internal fix it creates (as pair granular creates
// its NEIGH_HISTORY fix): per cell, the last force of every contact point the cell owns, with
// the point in the cell's body frame. It migrates with its cell and goes to restart files.

#ifdef FIX_CLASS
// clang-format off
FixStyle(BCM_CONTACT_HISTORY,FixBCMContactHistory);
// clang-format on
#else

#ifndef LMP_FIX_BCM_CONTACT_HISTORY_H
#define LMP_FIX_BCM_CONTACT_HISTORY_H

#include "fix.h"

#include "core/polyhedron.h"

#include <vector>

namespace LAMMPS_NS {

class FixBCMContactHistory : public Fix {
 public:
  FixBCMContactHistory(class LAMMPS *, int, char **);
  ~FixBCMContactHistory() override;
  int setmask() override { return 0; }

  // the force of owned cell i's point with `partner` (a cell's ID, or -(wall + 1)) nearest to
  // `body_point` within sqrt(max_d2); zero if none
  bcm::Vec3 find(int i, tagint partner, const bcm::Vec3 &body_point, double max_d2) const;
  // forget the owned cells' history, then record the points of this step
  void clear();
  void add(int i, tagint partner, const bcm::Vec3 &body_point, const bcm::Vec3 &force);

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 private:
  static constexpr int NHIST = 7;    // partner, body-frame point, force
  std::vector<std::vector<double>> history;
};

}    // namespace LAMMPS_NS

#endif
#endif
