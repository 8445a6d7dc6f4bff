/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifndef LMP_BCM_ALLGATHER_H
#define LMP_BCM_ALLGATHER_H

#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace LAMMPS_NS {

// every rank's `mine`, on all ranks, in rank order (the computes' global reductions)
inline std::vector<double> bcm_allgather(const std::vector<double> &mine, MPI_Comm world)
{
  int nprocs;
  MPI_Comm_size(world, &nprocs);
  int n = int(mine.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> all(std::size_t(offsets[nprocs - 1] + counts[nprocs - 1]));
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, world);
  return all;
}

// the sum of every rank's values, the same bits whatever the atoms' order and their ranks: the
// values gathered and added in increasing order (a sum that sets a model constant, such as
// the default bond stiffness or a wall's mass, must not change when a restart reorders the atoms);
// `count`: how many values the ranks hold in all
inline double bcm_sum_all(const std::vector<double> &mine, MPI_Comm world, std::size_t *count = nullptr)
{
  std::vector<double> all = bcm_allgather(mine, world);
  std::sort(all.begin(), all.end());
  double sum = 0.0;
  for (double x : all) sum += x;
  if (count) *count = all.size();
  return sum;
}

}    // namespace LAMMPS_NS

#endif
