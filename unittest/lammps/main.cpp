// main() of the BCM tests that run through LAMMPS: MPI around GoogleTest; -v shows LAMMPS output.
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cstring>
#include <mpi.h>

bool verbose = false;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleMock(&argc, argv);
  if ((argc > 1) && (strcmp(argv[1], "-v") == 0)) verbose = true;
  int rv = RUN_ALL_TESTS();
  MPI_Finalize();
  return rv;
}
