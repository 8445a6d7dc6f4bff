/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bcm/nscd,FixBCMNSCD);
// clang-format on
#else

#ifndef LMP_FIX_BCM_NSCD_H
#define LMP_FIX_BCM_NSCD_H

#include "fix.h"

#include "core/nlgs.h"
#include "core/polyhedron_contact.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Non-smooth contact dynamics of rigid polyhedral cells: the Moreau-Jean theta-method with a
// nonlinear Gauss-Seidel solver over contact points (physics.md §1.3, §4), replacing LAMMPS's
// time integration for the cells of the group; planar walls, fixed, velocity- or
// stress-controlled. Gauss-Seidel within a rank, Jacobi between ranks (algorithms.md §5).
class FixBCMNSCD : public Fix {
 public:
  FixBCMNSCD(class LAMMPS *, int, char **);
  ~FixBCMNSCD() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void post_run() override;
  void reset_dt() override {}
  double compute_scalar() override;
  double compute_vector(int) override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;

 private:
  // --- settings
  double theta, tol, relax, alert;
  int max_sweeps, check_every, order_style, seed;
  double mu_default;
  double regularize;    // compliance of bond points, relative to their Delassus diagonal
  std::vector<std::vector<double>> mu_type;    // per type pair, [1..ntypes]
  class BodyBCMCell *cells;
  class BondBCM *bond;    // bond_style bcm, or none
  class NeighList *list;
  double cutoff;

  // --- walls: planes x_d = position, a 1-DOF body each
  struct Wall {
    int dim, side;            // axis 0..2; side -1 = lo (normal +e_d), +1 = hi (normal -e_d)
    int style;                // FIXED, VELOCITY, STRESS
    double position, velocity, mass, mu;
    double value;             // prescribed velocity or stress
    std::string var;          // equal-style variable for it, or empty
    int ivar;
    double force;             // normal force from the cells in the last step (compressive > 0)
    double pos_m;             // position at the detection configuration
  };
  std::vector<Wall> walls;

  // --- per step
  std::vector<bcm::SolverBody> bodies;    // owned + ghost cells, then walls
  std::vector<bcm::Mat3> inv_mass0, inv_inertia0;
  std::vector<bcm::Vec3> xm, vstart, wstart;
  std::vector<bcm::Quat> qm;
  std::vector<double> mult;
  std::vector<bcm::SolverContact> contacts;
  std::vector<double> point_gaps;
  std::vector<int> owner;                 // per contact: local index of the cell holding its history
  std::vector<tagint> partner;            // per contact: other cell's tag, or -(wall + 1)
  std::vector<bcm::ConvexBody> shapes;
  std::vector<char> shaped;
  enum { VELOCITY, IMPULSE, MULTIPLICITY } comm_mode;

  // --- per-atom history: for the contacts a cell owns, 7 doubles each: partner tag (or
  //     -(wall + 1)), point in the cell's body frame, force in the world frame
  std::vector<std::vector<double>> history;

  // --- statistics
  int last_sweeps, last_contacts, last_points;
  double last_residual, last_min_gap;
  double du_ext, m_min;    // convergence floors of the step
  bigint nonconverged, nsteps, total_sweeps, total_point_sweeps, total_cells;
  double time_detect, time_solve;
  int warnings;

  void setup_bodies();
  void detect();
  struct BondPoints {
    int index;
    bcm::SolverContact::Law law;
    double cap_n, cap_t;
  };
  struct BondInfo {
    int a, b, type;
    double area;
    bcm::Vec3 n, center;
  };
  std::vector<BondInfo> bond_info;
  void add_contacts(int a, int b, const bcm::ContactManifold &m, int owner_local, tagint other, double mu,
                    const BondPoints *bp = nullptr);
  bool bonded(int i, tagint t) const;
  void detect_bonds();
  void break_bonds();
  const bcm::ConvexBody &shape(int i);
  void warm_start();
  void begin_sync();
  void end_sync();
  double wall_area(const Wall &w) const;
  double wall_target(Wall &w);
  double mu_of(int itype, int jtype) const { return mu_type[itype][jtype]; }
};

}    // namespace LAMMPS_NS

#endif
#endif
