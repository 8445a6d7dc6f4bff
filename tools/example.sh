#!/usr/bin/env bash
# Set up, build and run the example: examples/cells on 2 MPI ranks; the outputs (data file,
# restart, dumps, cells.png) land in examples/cells/.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
lmp=$("$top/tools/build.sh" | tail -n 1)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$top/examples/cells"
mpirun -np 2 "$lmp" -in in.cells -log log.cells
echo "example: outputs in $top/examples/cells (cells.png, cells.out.data, cells.restart, cells.dump)"
