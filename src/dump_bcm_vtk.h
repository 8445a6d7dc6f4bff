/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef DUMP_CLASS
// clang-format off
DumpStyle(bcm/vtk,DumpBCMVTK);
// clang-format on
#else

#ifndef LMP_DUMP_BCM_VTK_H
#define LMP_DUMP_BCM_VTK_H

#include "dump.h"

#include <string>

namespace LAMMPS_NS {

// dump ID group bcm/vtk N file [fragment c_ID]: the cells as polygons in a legacy VTK polydata
// file (ParaView), one file per snapshot ('*' in the name is replaced by the timestep), with
// per face its cell, grain, type, neighbour, whether its bond is lost and (with a compute
// bcm/fragments) its cell's fragment
class DumpBCMVTK : public Dump {
 public:
  DumpBCMVTK(class LAMMPS *, int, char **);
  void write() override;

 protected:
  void init_style() override;
  void write_header(bigint) override {}
  void pack(tagint *) override {}
  void write_data(int, double *) override {}

 private:
  class BodyBCMCell *cells;
  std::string fragment_id;
  class Compute *fragments;
};

}    // namespace LAMMPS_NS

#endif
#endif
