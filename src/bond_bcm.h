/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS
// clang-format off
BondStyle(bcm,BondBCM);
// clang-format on
#else

#ifndef LMP_BOND_BCM_H
#define LMP_BOND_BCM_H

#include "bond.h"

#include "core/nlgs.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Cohesive face bonds between the cells of a grain (doc/Howto_bcm.rst, "Bonds"): tensile
// strength C_t and shear strength C_s (stress units), lost for good when the face's normal
// force reaches C_t S or its tangential force C_s S. The style owns the bond's rules: the law
// of a face's points, the failure test, the removal of a broken bond from the topology, the
// counters and the log. fix bcm/nscd solves the bonds in its Gauss-Seidel sweep.
class BondBCM : public Bond {
 public:
  BondBCM(class LAMMPS *);
  ~BondBCM() override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void compute(int, int) override;
  double equilibrium_distance(int) override { return 0.0; }
  double single(int, double, int, int, double &) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void *extract(const char *, int &) override;

  enum Law { ELASTIC, TRESCA, MOHR };
  // default stiffness per unit area: a face opens (slides) by 1e-3 of the mean cell diameter at
  // its tensile (shear) strength
  static constexpr double DEFAULT_STIFFNESS = 1.0e3;
  enum Mode { INTACT = 0, TENSION = 1, SHEAR = 2 };

  // the law of each of the npoints points of a face of type `type` and area `area`, with the
  // impulse caps of a step h
  struct PointLaw {
    bcm::SolverContact::Law law;
    double cap_n, cap_t;      // impulse caps of the step (rigid laws)
    bcm::Vec3 compliance;     // (t, s, n), of the elastic law: 1 / (k s h^2), s = area / npoints
  };
  PointLaw point_law(int type, double area, int npoints, double h) const;
  // bonds of type `type` are elastic (solved with their grain's block), not rigid
  bool elastic(int type) const { return law[type] == ELASTIC; }
  // the failure mode of a face from its force: normal fn (> 0 compression), tangential ft;
  // `capped`: a point hit its cap (mohr: slipped or opened)
  int failure(int type, double area, double fn, double ft, bool capped) const;
  // normal and tangential stiffness per unit area of type `type`
  double normal_stiffness(int type) const;
  double tangential_stiffness(int type) const;
  // the larger of -F_n / (C_t S) and F_t / (C_s S): 1 at failure
  double load_ratio(int type, double area, double fn, double ft) const;

  struct Broken {
    tagint a, b, grain;
    int type, mode;
    double fn, ft, area;
    double x[3];    // face centroid
  };
  // this rank's broken bonds of the step: every rank removes all of them from its atoms and
  // special lists, they are counted and logged; returns the number over all ranks
  bigint process_broken(const std::vector<Broken> &mine);

  // every intact bond is listed once and joins two faces that coincide, as the cells' face
  // neighbour IDs name them: no vertex of one face farther than `alert` from the other's plane
  void check_faces(double alert) const;

  bigint initial_bonds() const { return nb0; }
  bigint lost_in_tension() const { return lost_tension; }
  bigint lost_in_shear() const { return lost_shear; }

 private:
  double *ct, *cs;    // per type
  double *kn, *kt;    // per type; 0: the default
  int *law, *breakable;
  double length;      // the mean cell diameter, for the default stiffness
  bigint nb0, lost_tension, lost_shear;    // bonds at the first run, lost in tension, in shear
  std::string logfile;
  FILE *fp;
  void allocate();
  void remove_bond(int i, tagint other);
};

}    // namespace LAMMPS_NS

#endif
#endif
