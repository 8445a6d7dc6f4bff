/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bcm/coordination,ComputeBCMCoordination);
// clang-format on
#else

#ifndef LMP_COMPUTE_BCM_COORDINATION_H
#define LMP_COMPUTE_BCM_COORDINATION_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID all bcm/coordination: the grains that fix bcm/nscd's contact points press
// together at the last step, over all ranks. Global vector (grains, pairs of grains in contact,
// mean coordination 2 pairs / grains, grains with no contact).
class ComputeBCMCoordination : public Compute {
 public:
  ComputeBCMCoordination(class LAMMPS *, int, char **);
  ~ComputeBCMCoordination() override;
  void init() override;
  void compute_vector() override;

 private:
  class FixBCMNSCD *fix;
};

}    // namespace LAMMPS_NS

#endif
#endif
