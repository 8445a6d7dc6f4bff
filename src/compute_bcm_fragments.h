/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bcm/fragments,ComputeBCMFragments);
// clang-format on
#else

#ifndef LMP_COMPUTE_BCM_FRAGMENTS_H
#define LMP_COMPUTE_BCM_FRAGMENTS_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

// compute ID group bcm/fragments [alpha a]: the fragments (cells that intact bonds join) of the
// group's cells, over all ranks. Global vector (fragments, grains, B_r, solid volume, d_min,
// d_max); per atom, the ID of its fragment (its lowest atom ID); local, one row per fragment
// (equivalent diameter, volume, grain ID, cells).
class ComputeBCMFragments : public Compute {
 public:
  ComputeBCMFragments(class LAMMPS *, int, char **);
  ~ComputeBCMFragments() override;
  void init() override;
  void compute_vector() override;
  void compute_peratom() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  double alpha;
  int nmax;
  double *fragment_id;
  std::vector<double> rows;    // the local rows, 4 per fragment this rank reports
  // label the fragments from the present bonds (every call: bonds may have changed within a step)
  void label();
};

}    // namespace LAMMPS_NS

#endif
#endif
