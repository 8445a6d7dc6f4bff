// Helpers shared by the BCM tests that run through LAMMPS.
#ifndef BCM_TESTING_H
#define BCM_TESTING_H

#include "input.h"
#include "lammps.h"
#include "testing/core.h"

#include <mpi.h>
#include <sstream>
#include <string>
#include <vector>

namespace bcm_testing {

// LAMMPSTest with this rank and the rank count, a file-name prefix per rank count (ctest runs
// each program on 1 and on 2 ranks in the same folder) and run() for several input lines
class Test : public LAMMPSTest {
 protected:
  int me = 0, nprocs = 1;
  std::string prefix;
  virtual const char *name() const = 0;
  void InitSystem() override
  {
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    prefix = std::string(name()) + "_np" + std::to_string(nprocs) + "_";
  }
  void run(const std::string &lines);
};

// input lines run one by one on an instance of LAMMPS (Test::run: the test's own, silent)
inline void run_lines(LAMMPS_NS::LAMMPS *lmp, const std::string &lines)
{
  std::istringstream in(lines);
  std::string line;
  while (std::getline(in, line)) lmp->input->one(line);
}

inline void Test::run(const std::string &lines)
{
  HIDE_OUTPUT([&] { run_lines(lmp, lines); });
}

// a LAMMPS on this rank alone, silent: the one-rank reference of a run on all ranks
inline LAMMPS_NS::LAMMPS *solo_lammps()
{
  const char *args[] = {"lmp", "-log", "none", "-echo", "none", "-screen", "none", nullptr};
  return new LAMMPS_NS::LAMMPS(7, (char **) args, MPI_COMM_SELF);
}

// every rank's values, concatenated in rank order, on every rank of comm
inline std::vector<double> allgather(const std::vector<double> &mine, MPI_Comm comm)
{
  int nprocs;
  MPI_Comm_size(comm, &nprocs);
  int n = int(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int p = 1; p < nprocs; ++p) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm);
  return all;
}

}    // namespace bcm_testing

#endif
