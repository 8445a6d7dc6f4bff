/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "compute_bcm_bonds.h"

#include "atom.h"
#include "bond_bcm.h"
#include "error.h"
#include "force.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeBCMBonds::ComputeBCMBonds(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg), bond(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal compute bcm/bonds command: expected compute ID group bcm/bonds");
  vector_flag = 1;
  size_vector = 6;
  extvector = 0;
  vector = new double[size_vector];
}

ComputeBCMBonds::~ComputeBCMBonds()
{
  delete[] vector;
}

void ComputeBCMBonds::init()
{
  bond = dynamic_cast<BondBCM *>(force->bond_match("bcm"));
  if (!bond) error->all(FLERR, "Compute bcm/bonds requires bond_style bcm");
}

void ComputeBCMBonds::compute_vector()
{
  invoked_vector = update->ntimestep;
  const double nb0 = bond->initial_bonds() > 0 ? double(bond->initial_bonds()) : 0.0;
  vector[0] = nb0;
  vector[1] = double(atom->nbonds);
  vector[2] = double(bond->lost_in_tension());
  vector[3] = double(bond->lost_in_shear());
  vector[4] = nb0 > 0 ? double(bond->lost_in_tension()) / nb0 : 0.0;
  vector[5] = nb0 > 0 ? double(bond->lost_in_shear()) / nb0 : 0.0;
}
