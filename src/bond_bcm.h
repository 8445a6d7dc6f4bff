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

#include <string>

namespace LAMMPS_NS {

// Cohesive face bonds between the cells of a grain: tensile strength C_t and shear strength
// C_s (stress units), lost for good when the face's normal force reaches C_t S or its
// tangential force C_s S. The style holds the coefficients, the counters and the log of broken
// bonds; fix bcm/nscd solves the bonds in its Gauss-Seidel sweep and decides failure.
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

  enum Law { TRESCA, MOHR };
  enum Mode { TENSION = 1, SHEAR = 2 };
  double *ct, *cs;      // per type
  int *law, *breakable;
  // counters: bonds at the first run, lost in tension, lost in shear (global)
  bigint nb0, lost_tension, lost_shear;
  // one broken bond: appended on rank 0 to the log file (if any)
  void log_broken(bigint step, tagint a, tagint b, tagint grain, int mode, double fn, double ft, const double *x);
  void flush_log();

 private:
  std::string logfile;
  FILE *fp;
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
