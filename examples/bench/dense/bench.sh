#!/usr/bin/env bash
# Dense packing of breakable glued grains (in.dense): the whole protocol (deposition, the lid
# brought down, then raised to 0.05 C_t) on 1, 2 and 4 MPI ranks; the first rank count's
# deposited sample loaded again on the other rank counts (the same sample: its loaded height and
# bonds across ranks), there with the ranks swept in turn (ranks gauss-seidel) and at once
# (ranks jacobi) side by side, and on one rank without the relaxation of stalled steps (stall 0);
# then, on one rank, the contact points swept one by one against solved in groups on the same
# first steps of the loading (in.load, from the deposited sample), and the rigid-bond solver
# (law tresca, the bonds swept point by point) against the elastic blocks on the same slice of
# the deposition. Prints summarize.py's numbers and fix bcm/nscd's timings per run.
#   examples/bench/dense/bench.sh [lmp] [ranks...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$("$here/../../../tools/build.sh" | tail -n 1)}
shift || true
ranks=${*:-1 2 4}
cd "$here"
timing() { grep -h "^Fix bcm/nscd" "$1" | sed 's/^/    /'; }
run_dense() {    # name ranks [in.dense -var options]
  local name=$1 np=$2
  shift 2
  rm -rf "$name" && mkdir -p "$name"
  mpirun -np "$np" "$lmp" -in in.dense -var out "$name" "$@" -log "$name/log.lammps" -screen none
  python3 summarize.py "$name"
  timing "$name/log.lammps"
}
for np in $ranks; do run_dense "np$np" "$np"; done
first=$(echo $ranks | awk '{print $1}')
sample="np$first/deposited.restart"
# on the first rank count this is np$first again, step for step; the other rank counts also with
# the ranks swept at once (ranks jacobi) instead of in turn
for np in $ranks; do
  [ "$np" = "$first" ] && continue
  run_dense "same_np$np" "$np" -var sample "$sample"
  run_dense "same_np${np}_jacobi" "$np" -var sample "$sample" -var solver "order forward groups 20 sweeps 4000 ranks jacobi"
done
run_dense same_stall0 1 -var sample "$sample" -var solver "order forward groups 20 sweeps 4000 stall 0"
for solver in "order random" "order forward groups 20"; do
  name=load_$(echo "$solver" | tr ' ' '_')
  rm -rf "$name" && mkdir -p "$name"
  "$lmp" -in in.load -var sample "$sample" -var out "$name" -var solver "$solver" \
    -log "$name/log.lammps" -screen none
  echo "== the first 200 steps of the loading, $solver, 1 rank"
  timing "$name/log.lammps" | head -1
  # sorted by sweeps first (Debian's awk has no asort)
  awk '!/^#/ && NR > 2 {print $2}' "$name/steps.txt" | sort -n | awk '{s[NR] = $1; if ($1 >= 1000) u++} END {
    printf "    %d steps, %d not converged, sweeps median %d, 99th percentile %d\n", NR, u, s[int((NR+1)/2)], s[int(0.99*NR)]}'
done
slice=1500
for law in elastic tresca; do
  rm -rf "slice_$law" && mkdir -p "slice_$law"
  "$lmp" -in in.dense -var law $law -var out "slice_$law" -var deposit $slice -var ramp 0 -var hold 0 \
    -log "slice_$law/log.lammps" -screen none
  echo "== the first $slice steps of the deposition, law $law, 1 rank"
  timing "slice_$law/log.lammps" | head -1
  python3 summarize.py "slice_$law" | grep -E "deposition|bonds lost|no bond"
done
