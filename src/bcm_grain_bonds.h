/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The intact bonds a rank solves (doc/Howto_bcm.rst, "Parallel scheme"): the cells joined by
// intact bonds (a grain, a fragment) are solved as one block, and every rank whose points touch
// such a block holds all of it, its ghost cells and all its bonds. The bonds a ghost cell stores
// are sent to its copies each step; a block that is not complete on a rank that needs it is an
// error (the ghost cutoff is too short), never a silently smaller block.

#ifndef LMP_BCM_GRAIN_BONDS_H
#define LMP_BCM_GRAIN_BONDS_H

#include "lmptype.h"

#include <vector>

namespace LAMMPS_NS {

class BCMGrainBonds {
 public:
  BCMGrainBonds(class LAMMPS *, class Fix *fix);

  struct Bond {
    int a, b;        // local indices (owned or ghost), tag[a] < tag[b]
    int type;
    bool decided;    // stored by an owned cell: this rank decides whether it breaks
  };
  // the intact bonds of every block that has an owned cell or a cell with used[i] != 0
  std::vector<Bond> held(const std::vector<char> &used);
  // the largest distance between two cells of one grain with intact bonds, for the ghost cutoff
  double largest_grain() const;

  // forward communication of each cell's stored bonds: doubles per atom, and the callbacks
  int comm_size() const;
  bool sharing() const { return active; }
  int pack_forward(int n, int *list, double *buf) const;
  void unpack_forward(int n, int first, double *buf);

 private:
  class LAMMPS *lmp;
  class Fix *fix;
  bool active;
  // per ghost: the number of intact bonds of the cell, and the (partner, type) of those it stores
  std::vector<int> ghost_nbonds;
  std::vector<std::vector<std::pair<tagint, int>>> ghost_stored;
};

}    // namespace LAMMPS_NS

#endif
