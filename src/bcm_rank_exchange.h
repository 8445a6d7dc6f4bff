/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// How the Gauss-Seidel sweeps of fix bcm/nscd on several MPI ranks are coupled
// (doc/Howto_bcm.rst, "Parallel scheme"). Gauss-Seidel between ranks (the default): a sweep
// runs in phases, one per colour of ranks; a rank sweeps the points on cells that other ranks'
// points move too (shared cells) in its colour's phase only, and after each phase the cells'
// velocity changes go to their owners and the owners' velocities out to the ghosts (of the
// cells that a copy other than the owner's has points on: no point reads the others). Jacobi
// between ranks (ranks jacobi, and whenever the colours do not separate the ranks sharing a
// cell): one phase, a cell touched by contacts of k ranks has its inverse mass and inertia
// times k within a sweep (mass splitting), and so has a block of cells its stiffness divided by
// k; after each sweep the impulses on ghost copies of a rigid cell go back to its owner, which
// adds them with the true mass (a block's cells send their velocity changes, and the owner
// takes their mean over the k copies). Either way stress walls are split by the ranks touching
// them and add the impulses of every rank after each phase.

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
  // Gauss-Seidel between ranks where the colours of the ranks allow it (true), or Jacobi
  void prefer_gauss_seidel(bool yes) { gauss_seidel_wanted = yes; }
  // the number of ranks touching each cell; then the coupling of this step and the bodies'
  // inverse masses for the sweeps (split by those numbers where the coupling is Jacobi)
  void split_masses(const std::vector<bcm::SolverContact> &contacts);
  // this step is Gauss-Seidel between ranks; if not, Jacobi: a block's copy on each of k ranks
  // has 1/k of its stiffness, and carries 1/k of its bonds' forces
  bool gauss_seidel() const { return gs_step; }

  void begin_sweep(std::vector<bcm::SolverBody> &bodies) override;
  void end_sweep(std::vector<bcm::SolverBody> &bodies) override;
  void sum(double *values, int n) override;
  int phases() const override { return nphases; }
  int own_phase() const override { return own; }
  bool shared(const bcm::SolverContact &c) const override;
  void end_phase(std::vector<bcm::SolverBody> &bodies) override;
  void settled(std::vector<bcm::SolverBody> &bodies) override;
  // which cells are in a block (after BodyBlocks::build): they exchange velocity changes
  void set_blocks(const bcm::BodyBlocks &blocks);
  // the number of ranks whose points touch cell i (after split_masses)
  double multiplicity(int i) const { return std::max(1.0, mult[i]); }

  // the fix's communication callbacks (8 doubles per atom at most: 6 for a velocity, one per
  // colour of ranks)
  static constexpr int COMM_SIZE = 8;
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
  enum { VELOCITY, CHANGE, MULTIPLICITY, USERS } mode;
  std::vector<double> mult;            // per cell: ranks with contacts on it (0: none)
  std::vector<double> users;           // per cell and colour of ranks: copies with contacts on it
  bool gauss_seidel_wanted = true;
  int ncolors = 1, rank_color = 0;     // the colours of ranks (by the parity of their place in the grid)
  bool gs_step = false;                // this step's coupling
  int nphases = 1, own = 0;            // its phases and this rank's (1 and 0: Jacobi)
  // Gauss-Seidel: the cells' velocity changes of a phase summed at their owners, then shared
  void add_changes(std::vector<bcm::SolverBody> &bodies);
  std::vector<bcm::Vec3> vstart, wstart;    // velocities at the start of the sweep
  std::vector<bcm::Vec3> dv, dw;    // per cell: the impulses (rigid) or velocity changes (block) of the sweep
  std::vector<char> in_block;
  bool alone = false;    // one rank and no ghost copies: the sweeps' velocities are final
  // per cell, known to every copy after split_masses: a copy other than the owner's has points
  // on it. From then to the end of the step only those cells' velocities and changes are sent:
  // the others are moved by their owner alone, and their ghost copies are read by no point
  std::vector<double> remote;
  bool remote_only = false;
};

}    // namespace LAMMPS_NS

#endif
