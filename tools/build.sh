#!/usr/bin/env bash
# Set up (Debian packages, pinned LAMMPS source) and build lmp with BCM plus the tests.
#   tools/build.sh [extra cmake -D options]       build folder: $BCM_BUILD_DIR (default build/)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${BCM_BUILD_DIR:-$top/build}
"$top/tools/setup-debian.sh"
# ccache: paths inside the checkout become relative, so another clone reuses the cache
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache} CCACHE_BASEDIR=$top CCACHE_NOHASHDIR=true
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
mkdir -p "$build"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$top" -B "$build" -G Ninja -D CMAKE_CXX_COMPILER_LAUNCHER=ccache -D CMAKE_C_COMPILER_LAUNCHER=ccache "$@"
elif [ $# -gt 0 ]; then
  cmake "$build" "$@"
fi
cmake --build "$build" -j "$(nproc)"
echo "$build/lmp"
