#!/usr/bin/env bash
# Set up, build and run every BCM test (core unit tests, LAMMPS tests on 1 and 2 MPI ranks).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${BCM_BUILD_DIR:-$top/build}
"$top/tools/build.sh" "$@" > /dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$build" && ctest --output-on-failure -j 2
