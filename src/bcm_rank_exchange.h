/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// How the Gauss-Seidel sweeps of fix bcm/nscd on several MPI ranks are coupled
// (doc/Howto_bcm.rst, "Parallel scheme"): a cell touched by contacts of k ranks has its
// inverse mass and inertia times k within a sweep (mass splitting), and so has a block of cells
// its stiffness divided by k; after each sweep the impulses on ghost copies of a rigid cell go
// back to its owner, which adds them with the true mass (a block's cells send their velocity
// changes, and the owner takes their mean over the k copies), and the owners' velocities go out
// to the ghosts; stress walls add the impulses of every rank.

#ifndef LMP_BCM_RANK_EXCHANGE_H
#define LMP_BCM_RANK_EXCHANGE_H

#include "lmptype.h"

#include "core/nlgs_solver.h"

#include <algorithm>
#include <vector>

namespace LAMMPS_NS {

class BCMRankExchange : public bcm::RankExchange {
 public:
  // `fix` is the fix whose forward/reverse communication callbacks call the pack functions below
  BCMRankExchange(class LAMMPS *, class Fix *fix, class BCMWalls &walls);

  // the step's bodies: cells [0, nall) (owned, then ghosts), then the walls, with their true
  // inverse masses and inertias
  void attach(std::vector<bcm::SolverBody> *bodies, const std::vector<bcm::Mat3> *inv_mass,
              const std::vector<bcm::Mat3> *inv_inertia);
  // ghosts get their owners' velocities
  void share_velocities();
  // the bodies' inverse masses for the sweeps, split by the number of ranks touching them
  void split_masses(const std::vector<bcm::SolverContact> &contacts);

  void begin_sweep(std::vector<bcm::SolverBody> &bodies) override;
  void end_sweep(std::vector<bcm::SolverBody> &bodies) override;
  void sum(double *values, int n) override;
  // which cells are in a block (after BodyBlocks::build): they exchange velocity changes
  void set_blocks(const bcm::BodyBlocks &blocks);
  // the number of ranks whose points touch cell i (after split_masses)
  double multiplicity(int i) const { return std::max(1.0, mult[i]); }

  // the fix's communication callbacks (6 doubles per atom at most)
  static constexpr int COMM_SIZE = 6;
  int pack_forward(int n, int *list, double *buf) const;
  void unpack_forward(int n, int first, double *buf);
  int pack_reverse(int n, int first, double *buf) const;
  void unpack_reverse(int n, int *list, double *buf);

 private:
  class LAMMPS *lmp;
  class Fix *fix;
  class BCMWalls &walls;
  std::vector<bcm::SolverBody> *bodies;
  const std::vector<bcm::Mat3> *inv_mass, *inv_inertia;
  enum { VELOCITY, CHANGE, MULTIPLICITY } mode;
  std::vector<double> mult;            // per cell: ranks with contacts on it (0: none)
  std::vector<double> users;           // reverse-communication buffer of the multiplicities
  std::vector<bcm::Vec3> vstart, wstart;    // velocities at the start of the sweep
  std::vector<bcm::Vec3> dv, dw;    // per cell: the impulses (rigid) or velocity changes (block) of the sweep
  std::vector<char> in_block;
  bool alone = false;    // one rank and no ghost copies: the sweeps' velocities are final
};

}    // namespace LAMMPS_NS

#endif
