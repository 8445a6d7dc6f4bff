/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// fix bcm/nscd: non-smooth contact dynamics of rigid polyhedral cells (doc/Howto_bcm.rst), the
// Moreau-Jean theta-method with a nonlinear Gauss-Seidel solver over contact and bond points,
// in place of LAMMPS's time integration. fix_bcm_nscd.cpp holds the keywords, the order of a
// step, bond failure and the outputs, fix_bcm_nscd_points.cpp the point set of a step; the
// walls, the contact history, the coupling between ranks and the solver have their own files.

#ifdef FIX_CLASS
// clang-format off
FixStyle(bcm/nscd,FixBCMNSCD);
// clang-format on
#else

#ifndef LMP_FIX_BCM_NSCD_H
#define LMP_FIX_BCM_NSCD_H

#include "fix.h"

#include "core/body_blocks.h"
#include "core/bond_face.h"
#include "core/nlgs_solver.h"
#include "core/polyhedron_contact.h"

#include <functional>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixBCMNSCD : public Fix {
 public:
  FixBCMNSCD(class LAMMPS *, int, char **);
  ~FixBCMNSCD() override;
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_exchange() override;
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

  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;
  int modify_param(int, char **) override;

  // the pairs of grains (molecule IDs, lower first, each once) that this rank's contact points
  // press together at the last step; collected from the next step on once asked for
  void request_touching_grains() { touching_wanted = true; }
  const std::vector<std::pair<tagint, tagint>> &touching_grains() const { return touching; }

 private:
  bool solver_keyword(const std::string &key, const std::function<const char *()> &value);
  std::vector<int> point_tiles() const;
  struct Settings {
    double theta = 0.5;
    double alert = -1.0;          // < 0: 2% of the largest cell radius
    double mu = 0.4;              // cell-cell friction unless mu/pair says otherwise
    double regularize = 0.05;     // proximal term of rigid bond points within the sweeps, relative to W
    int seed = 12345;
    double tile = 0.0;            // order random/tile: the tiles' edge (0: 4 neighbour cutoffs)
    bool gauss_seidel = true;     // between ranks (ranks gauss-seidel), else Jacobi
    // how the sweeps read each block's K^-1 (inverse auto, float or double)
    bcm::BodyBlocks::Storage inverse = bcm::BodyBlocks::Storage::by_size;
    bcm::NlgsOptions nlgs;
  } settings;
  std::vector<std::vector<double>> mu_type;    // per type pair, [1..ntypes]
  std::unique_ptr<class BCMWalls> walls;
  std::unique_ptr<class BCMRankExchange> exchange;
  std::unique_ptr<class BCMGrainBonds> grain_bonds;
  std::unique_ptr<class BCMRankCuts> cuts;    // the sub-domains a restart file was written on
  class FixBCMContactHistory *history;
  class BodyBCMCell *cells;
  class BondBCM *bond;    // bond_style bcm, or none
  class NeighList *list;
  double cutoff;

  // --- the step: cells [0, nall) (owned, then ghosts), then the walls
  std::vector<bcm::SolverBody> bodies;
  std::vector<bcm::Mat3> inv_mass0, inv_inertia0;    // before mass splitting
  std::vector<bcm::Vec3> xm;                         // predicted configuration
  std::vector<bcm::Quat> qm;
  std::vector<bcm::ConvexBody> shapes;               // at the predicted configuration, on demand
  // the cell pairs of the neighbor list that can come within the alert distance before it is
  // rebuilt, in its order, each with the face or edge pair that separated it at the last step;
  // made anew with the list
  struct CandidatePair {
    int a, b;    // a has the lower ID
    bcm::SeparatingFeature separating;
    int motion;    // its element of pair_motion once a test has bounded its separation, or -1
  };
  std::vector<CandidatePair> candidates;
  // per candidate pair whose separation a test has bounded since the list was built (along
  // every axis, or along its cells' faces): b's pose in a's frame at its last test and the
  // bounds, whose travels are those of b's vertices in a's frame and of a's in b's since (the
  // two cells' common motion, most of theirs in a compaction, does not count)
  struct PairMotion {
    bcm::Vec3 x;
    bcm::Quat q;
    bcm::SeparationBound bound;
  };
  std::vector<PairMotion> pair_motion;
  void relative_pose(int a, int b, bcm::Vec3 &x, bcm::Quat &q) const;
  bcm::SeparationBound &moved_bound(const CandidatePair &pair);
  bool candidates_stale = true;    // set up again at the start of a run
  void select_candidates();
  // the bounding spheres of cells a and b are more than `margin` apart
  bool spheres_apart(int a, int b, double margin) const;
  std::vector<char> shaped;
  std::unordered_map<tagint, bcm::ConvexBody> body_frame;    // per cell ID, built on first use
  // per slot of shapes: the cell placed there last and its body frame (an element of
  // body_frame, which does not move): the same cell again is moved, not copied
  struct PlacedFrom {
    tagint tag = 0;
    const bcm::ConvexBody *body = nullptr;
  };
  std::vector<PlacedFrom> placed_from;
  struct TagPairHash {
    std::size_t operator()(const std::pair<tagint, tagint> &p) const noexcept
    {
      return std::hash<tagint>()(p.first) * 0x9e3779b97f4a7c15ULL ^ std::hash<tagint>()(p.second);
    }
  };
  // per bond (lower cell ID first): the corners that carry it, found on first use in a run
  std::unordered_map<std::pair<tagint, tagint>, bcm::BondCorners, TagPairHash> bond_corners;
  std::vector<bcm::SolverContact> contacts;
  struct PointInfo {
    double gap;
    int owner;          // local index of the cell holding its history
    tagint partner;     // the other cell's ID, or -(wall + 1)
  };
  std::vector<PointInfo> point_info;
  struct BondInfo {
    int a, b, type;
    bool decided;    // this rank decides its failure (a copy elsewhere does not)
    double area;
    bcm::Vec3 n, center;
  };
  std::vector<BondInfo> bond_info;
  bcm::BodyBlocks blocks;    // the cells joined by elastic bonds

  // --- the energy account (cumulative but for kinetic and residual)
  struct Energy {
    double kinetic = 0.0, external = 0.0, walls = 0.0, dissipated = 0.0, residual = 0.0;
    double elastic = 0.0, released = 0.0;    // stored in the bonds; released by broken bonds
    // of the last step: the change of the dissipation the time discretisation makes, of either
    // sign (doc/Howto_bcm.rst, "Energy account")
    double remainder = 0.0;
  } energy;
  std::vector<bcm::Vec3> v_start, w_start;    // every body's velocity at the start of the step
  void energy_begin();
  void energy_end();

  // --- statistics
  int last_sweeps, last_contacts, last_points;
  double last_residual, last_min_gap;
  double last_energy_tol;    // tol times sum W R . R at the last check of the last step (J)
  // swept: the points the sweeps solve (not the bond points inside a block, solved with it)
  // nonconverged goes on from a restart (output 5); own_nonconverged, in the run summary, is
  // over this fix's steps only, as nsteps is
  bigint nonconverged, own_nonconverged, stalled, nsteps;
  bigint gauss_seidel_steps = 0;    // on several ranks: the steps Gauss-Seidel between them
  bigint total_shared_points = 0, total_all_points = 0;    // points on shared cells, all points
  bigint total_sweeps, total_point_sweeps, total_swept_sweeps, last_swept, total_cells;
  // the edge searches and the searches of a cell's faces that a pair's separation bounds left out
  bigint total_edges_bounded = 0, total_faces_bounded = 0;
  double time_detect, time_solve, time_sweeps;    // time_sweeps: inside nlgs_solve, part of time_solve
  int warnings;

  void setup_bodies();
  void detect();
  void detect_bonds();
  void add_contacts(int a, int b, const bcm::ContactManifold &m, int owner_local, tagint other, double mu);
  void add_bond_points(const bcm::BondFace &face, int owner_local, tagint other, const BondInfo &bi);
  bool bonded(int i, tagint t) const;
  const bcm::ConvexBody &shape(int i);
  bcm::Vec3 body_point(int own, const bcm::SolverContact &c) const;
  bcm::Vec3 warm_start(int own, tagint other, const bcm::SolverContact &c) const;
  bcm::NlgsResult solve();
  void store_velocities();
  void break_bonds();
  // the share of an elastic bond point's impulse and energy that this rank's copy stands for
  double copy_share(const bcm::SolverContact &c) const;
  void store_history();
  bool touching_wanted = false;
  std::vector<std::pair<tagint, tagint>> touching;
  void collect_touching_grains();
  double mu_of(int itype, int jtype) const { return mu_type[itype][jtype]; }
};

}    // namespace LAMMPS_NS

#endif
#endif
