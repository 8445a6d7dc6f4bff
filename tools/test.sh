#!/usr/bin/env bash
# Set up, build and run every BCM test (core unit tests, LAMMPS tests on 1 and 2 MPI ranks).
#   tools/test.sh [--sanitize] [extra cmake -D options]
# --sanitize: a separate build (build-sanitize/) with AddressSanitizer and
# UndefinedBehaviorSanitizer; any report fails the test that produced it.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  export BCM_BUILD_DIR=${BCM_BUILD_DIR:-$top/build-sanitize}
  set -- -D BCM_SANITIZE=ON -D CMAKE_BUILD_TYPE=RelWithDebInfo "$@"
  # MPI and LAMMPS keep allocations until exit: leaks are not what is checked here
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fi
build=${BCM_BUILD_DIR:-$top/build}
"$top/tools/build.sh" "$@" > /dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$build" && ctest --output-on-failure -j 2
