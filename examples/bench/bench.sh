#!/usr/bin/env bash
# Benchmark of fix bcm/nscd: 1,250 and 10,000 cells (grains of 10 cells under a loaded lid),
# one MPI rank; prints per sample: cells, contact points, sweeps per step, time per step,
# ns per contact point per sweep, detection us per cell.
#   examples/bench/bench.sh [lmp]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$("$here/../../tools/build.sh" | tail -n 1)}
cd "$here"
printf "%8s %10s %8s %12s %14s %14s\n" cells points sweeps "s/step" "ns/pt/sweep" "us/cell detect"
for case in "125 10" "1000 3"; do
  set -- $case
  "$lmp" -in in.bench -var ngrains "$1" -var steps "$2" -log "log.bench.$1" -screen none
  points=$(awk '/^ *Step/{getline; while ($1 ~ /^[0-9]+$/) {p=$4; getline}} END{print p}' "log.bench.$1")
  awk -v cells=$(( $1 * 10 )) -v points="$points" '/^Fix bcm\/nscd/ {
        for (i = 1; i <= NF; i++) {
          if ($i == "sweeps" && $(i+1) == "per") sweeps = $(i-1);
          if ($i == "step" && $(i-1) == "per" && $(i-2) == "time") tps = $(i+1);
          if ($i == "us") det = $(i-1);
          if ($i == "ns") ns = $(i-1);
        }
        printf "%8d %10d %8s %12s %14s %14s\n", cells, points, sweeps, tps, ns, det }' "log.bench.$1"
done
