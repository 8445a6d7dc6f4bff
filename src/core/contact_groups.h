/* BCM core: the contact points between the same two bodies (or blocks of cells) solved together
   inside a Gauss-Seidel sweep (doc/Howto_bcm.rst, "Solver"). Two stiff grains touching face to
   face do so through several points whose impulses are almost indeterminate; point by point,
   the sweeps share the load between them very slowly. A group keeps the exact coupling
   W_ij = H_i^T M^-1 H_j of its points (through the blocks' K^-1) and iterates on it alone, a
   small dense problem with no body update, before its impulse changes are applied to the bodies
   at once. A group of one point is the plain point update. */
#ifndef BCM_CORE_CONTACT_GROUPS_H
#define BCM_CORE_CONTACT_GROUPS_H

#include "core/nlgs.h"

#include <Eigen/Dense>

#include <vector>

namespace bcm {

class ContactGroups {
 public:
  // larger groups are only swept within (the direct solve of a group costs (3 m)^3)
  static constexpr int MAX_DIRECT = 16;

  // group the points of `swept` by the pair of blocks (a cell outside a block, a wall: itself)
  // that they join; blocks may be null
  void build(const std::vector<SolverContact> &points, const std::vector<int> &swept,
             const std::vector<SolverBody> &bodies, const BodyBlocks *blocks);

  int ngroups() const { return int(groups.size()); }
  const std::vector<int> &points_of(int g) const { return groups[g].points; }

  // the groups in the order of their first point in `point_order`
  void order(const std::vector<int> &point_order, std::vector<int> &group_order) const;

  // one sweep over the groups in `group_order`: each group makes at most `inner` passes over its
  // own points (the direct step before the second), until the change of a pass is below
  // inner_tol of its impulses; the Quad sums of its updates when `measured` (core/nlgs.h, sweep)
  QuadSums sweep(std::vector<SolverContact> &points, const std::vector<int> &group_order,
                 std::vector<SolverBody> &bodies, double relax, const BodyBlocks *blocks, int inner,
                 double inner_tol, bool measured = true);

 private:
  struct Group {
    std::vector<int> points;
    std::vector<Mat3> W;    // coupling of points i and j at W[i * m + j]
    bool direct = false;    // Coulomb points only, at most MAX_DIRECT: solved directly
  };
  // the storage of one group's solve, kept from group to group and sweep to sweep
  struct Scratch {
    std::vector<Vec3> u, r0, free, slide_dir, rnew, unew;
    std::vector<ContactStatus> status;
    std::vector<int> offset;
    Eigen::MatrixXd A;
    Eigen::VectorXd rhs, y, now;
  };
  // one solve of the group's conditions as linear equations, the points' statuses fixed
  void active_set_step(const Group &g, std::vector<SolverContact> &points);
  std::vector<Group> groups;
  Scratch scratch;
  std::vector<int> group;    // per point: its group, -1 if not swept
};

}    // namespace bcm

#endif
