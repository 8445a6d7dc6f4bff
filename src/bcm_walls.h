/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The planar walls of fix bcm/nscd: keyword parsing, their prescribed motion or stress,
// their one-degree-of-freedom bodies in the solver, forces summed over ranks, restart state
// and their part of the fix's output vector (doc/Howto_bcm.rst, "Walls").

#ifndef LMP_BCM_WALLS_H
#define LMP_BCM_WALLS_H

#include "pointers.h"

#include "core/nlgs.h"
#include "core/polyhedron_contact.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class BCMWalls : protected Pointers {
 public:
  enum Style { FIXED, MOVING, STRESS };
  struct Wall {
    int dim, side;          // axis 0..2; side -1 = lo (normal +e_d), +1 = hi (normal -e_d)
    Style style;
    double position, velocity, mass, mu;
    double vmax;            // stress walls: the largest speed into the sample (infinite: none)
    double value;           // prescribed velocity or stress
    std::string var;        // equal-style variable for it, or empty
    int ivar;
    double force;           // normal force from the cells in the last step (compressive > 0)
    double pos_m;           // position at the detection configuration
    double v_start, push;   // this step: velocity before it, and the imposed force (stress walls)
    double v_free;          // this step: the velocity without the speed limit (stress walls)
  };

  BCMWalls(class LAMMPS *, const std::string &fix_style);

  // the keyword `wall face style position [value] [mass M] [vmax V] [wmu mu]` at arg[iarg] ("wall"):
  // returns the index after it
  int parse(int iarg, int narg, char **arg);
  std::size_t size() const { return walls.size(); }
  const Wall &operator[](std::size_t k) const { return walls[k]; }

  // variables found; stress walls without a mass get `default_mass`
  void init(double default_mass);
  // the walls stand on non-periodic axes, in the box, lo below hi, with every cell of the
  // group on their inner side; the prescribed values are finite, stresses >= 0, areas > 0
  void setup(int groupbit);
  // every cell of the group is on the side of each wall where the cells belong; step < 0: at
  // the start of a run
  void check_sides(int groupbit, bigint step) const;

  // the walls' bodies bodies[first + k] at the detection configuration of a step of h
  void predict(double h, double theta, int first, std::vector<bcm::SolverBody> &bodies,
               std::vector<bcm::Mat3> &inv_mass);
  // the outward plane of wall k, seen by the cells: {x : normal . x = offset}
  void plane(std::size_t k, bcm::Vec3 &normal, double &offset) const;

  // after a sweep: each stress wall moves by the impulses of every rank
  void sum_impulses(int first, std::vector<bcm::SolverBody> &bodies, const std::vector<bcm::Mat3> &inv_mass);
  // per wall, the number of ranks with contacts on it (mass splitting)
  std::vector<double> multiplicity(const std::vector<bcm::SolverContact> &contacts, int first) const;
  // after the solve: forces from the contacts' impulses and the walls' new velocities
  void collect_forces(const std::vector<bcm::SolverContact> &contacts, int first, const std::vector<bcm::SolverBody> &bodies,
              double h);
  // the end of the step
  void correct(double h, double theta);
  // the impulse the speed limit of stress wall k took in the last step (along its axis)
  double brake(std::size_t k) const { return walls[k].mass * (walls[k].velocity - walls[k].v_free); }

  // the fix's output vector: position, velocity, force of each wall
  static constexpr int NOUTPUT = 3;
  double output(int index) const;

  // restart state (rank 0 writes it, every rank reads it)
  void pack_restart(std::vector<double> &buf) const;
  int unpack_restart(const double *buf);    // the number of values read

 private:
  std::string style;    // of the fix, for messages
  std::vector<Wall> walls;
  double target(const Wall &w) const;
  void check_target(const Wall &w, double value) const;
  static std::string name(const Wall &w);
  double area(const Wall &w) const;
  // the velocity of stress wall w along its axis, its speed into the sample capped at vmax
  static double limited(const Wall &w, double velocity);
};

}    // namespace LAMMPS_NS

#endif
