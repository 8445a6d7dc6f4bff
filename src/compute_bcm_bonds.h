/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bcm/bonds,ComputeBCMBonds);
// clang-format on
#else

#ifndef LMP_COMPUTE_BCM_BONDS_H
#define LMP_COMPUTE_BCM_BONDS_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID all bcm/bonds: the bond counters of bond_style bcm as a global vector
// (N_b0, intact, lost in tension, lost in shear, l_t / N_b0, l_s / N_b0)
class ComputeBCMBonds : public Compute {
 public:
  ComputeBCMBonds(class LAMMPS *, int, char **);
  ~ComputeBCMBonds() override;
  void init() override;
  void compute_vector() override;

 private:
  class BondBCM *bond;
};

}    // namespace LAMMPS_NS

#endif
#endif
