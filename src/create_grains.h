/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(create_grains,CreateGrains);
// clang-format on
#else

#ifndef LMP_CREATE_GRAINS_H
#define LMP_CREATE_GRAINS_H

#include "command.h"
#include "core/polyhedron.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// create_grains N region-ID seed keyword value ...
// N convex grains on a lattice inside a region, each cut into n_cl Voronoi cells (one
// bcm/cell atom each, molecule ID = grain), every shared face of a grain bonded.
class CreateGrains : public Command {
 public:
  CreateGrains(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  bcm::Polyhedron read_shape(const std::string &file);
  // the first `wanted` lattice sites where a grain of that radius fits (all if fewer)
  std::vector<bcm::Vec3> lattice_sites(class Region *region, double pitch, double radius, bigint wanted);
};

}    // namespace LAMMPS_NS

#endif
#endif
