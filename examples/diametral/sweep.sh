#!/usr/bin/env bash
# The crushing force of the diametral test over C_t = C_s = 0.1, 1 and 10 MPa, with the time step
# scaled as C_t^(-1/2) and the plate velocity as C_t^(1/2): the peak over C_t d^2 is one number.
#   examples/diametral/sweep.sh [lmp]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$("$here/../../tools/build.sh" | tail -n 1)}
for ct in 1e5 1e6 1e7; do
  dir="$here/sweep_ct$ct"
  mkdir -p "$dir" && cd "$dir"
  mpirun -np 2 "$lmp" -in "$here/in.diametral" -var ct $ct -log log.diametral -screen none
  peak=$(python3 "$here/peak.py" force.txt)
  force=$(echo "$peak" | awk '{print $4}')
  echo "C_t = $ct Pa: F_peak / (C_t d^2) = $(python3 -c "print(f'{$force / ($ct * 1e-6):.4f}')"); $peak"
done
