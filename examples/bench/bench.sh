#!/usr/bin/env bash
# Benchmark of fix bcm/nscd, one MPI rank:
#   - in.bench: 1,250 and 10,000 cells (grains of 10 cells under a loaded lid, 100 sweeps a step);
#   - dense: the deposited sample of dense/in.dense (125 glued grains, 1,250 cells), alone and
#     tiled 3 x 3 (11,250 cells) and 6 x 6 (45,000 cells), its first 20 loading steps at tol 1e-4
#     (dense/in.load): how time and memory grow with the sample (the same steps at every size:
#     the first step also builds every cell's shape and bond corners); only if that sample exists (run
#     dense/bench.sh, or in.dense alone, first; BCM_DENSE_SAMPLE names another); and the 3 x 3
#     tiling swept point by point in random order, as the compaction's loading is (5 steps);
#     and the sample alone, tiled 3 x 3 and 6 x 6 swept in random order (random1, 3, 6) and in
#     random order of cubes of space (rtile1, 3, 6: order random/tile, its default tile), 5
#     steps each, side by side: how the random orders' cost grows.
# Prints per sample and per build: cells, contact points, sweeps per step, time per step, the
# solver's set-up per step, ns of the sweeps per contact point per sweep (all points, bond points
# included) and per swept point (not the bond points a grain's block solves), detection us per
# cell, and the memory fix bcm/nscd reports.
# Then the dense case on 1, 2 and 4 ranks (BCM_BENCH_RANKS) with the first build, the ranks
# swept in turn (ranks gauss-seidel, the default) and at once (ranks jacobi) side by side: time
# per step, speed-up over 1 rank, sweeps per step, and where the lid and the mean cell height
# end. BCM_BENCH_RANKS_ONLY=1 runs this part alone.
# First, the core's sweep alone on synthetic grains (sweep/bench_sweep.cpp, the program
# bcm_bench_sweep of the first build's folder): ns per swept point per sweep at
# 1,250, 10,000 and 40,960 cells, in forward and random order, in random order of tiles of
# 2 x 2 x 2 grains, and with every point on the same
# two grains (their K^-1 in the caches), each with K^-1 read in double and in float side by
# side. BCM_BENCH_SWEEP_ONLY=1 runs this part alone.
# With BCM_PAPER="file upto", also the paper's sample (compaction example, 1000 grains) from that
# restart file of its loading up to step upto, on 1 and 2 ranks (the row's points are its last
# step's).
# BCM_PAPER_ONLY=1 runs this part alone.
# With several builds (each an lmp command, quoted if it has words), their runs alternate
# sample by sample, so that old and new are measured side by side on a noisy machine:
#   examples/bench/bench.sh [lmp ...]
#   examples/bench/bench.sh build/lmp "env LD_LIBRARY_PATH=old/build old/build/lmp"
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -eq 0 ]; then set -- "$("$here/../../tools/build.sh" | tail -n 1)"; fi
cd "$here"
sample=${BCM_DENSE_SAMPLE:-$here/dense/np1/deposited.restart}
row() {    # label cells log
  awk -v label="$1" -v cells="$2" '
    /^ *Step/ {inrun = 1; for (i = 1; i <= NF; i++) if ($i == "v_points" || $i == "f_nscd[4]") col = i; next}
    inrun && $1 ~ /^[0-9]+$/ && col {points = $col}
    /^Loop time/ {inrun = 0}
    /^Fix bcm\/nscd/ {
      for (i = 1; i <= NF; i++) {
        if ($i == "sweeps" && $(i+1) == "per") sweeps = $(i-1);
        if ($i == "step" && $(i-1) == "per" && $(i-2) == "time") tps = $(i+1);
        if ($i == "us") det = $(i-1);
        if ($i == "set-up") setup = $(i+1);
        if ($i == "ns") ns = $(i-1);
        if ($i == "bytes") mem = $(i-1);
        if ($i == "swept" && $(i-1) == "per") swept = $(i-2);
      }
    }
    END {printf "%-10s %8d %10s %8s %10s %10s %12s %12s %14s %12s\n", label, cells, points, sweeps, tps, setup, ns, swept, det,
      mem}' "$3"
}
first=${1##* }    # the first build's lmp (the last word of its command)
if [ -f "$(dirname "$first")/CMakeCache.txt" ] && [ -z "${BCM_PAPER_ONLY:-}" ]; then
  echo "the core's sweep alone, synthetic grains of 10 cells (examples/bench/sweep/bench_sweep.cpp)"
  cmake --build "$(dirname "$first")" --target bcm_bench_sweep > /dev/null
  "$(dirname "$first")/bcm_bench_sweep" 5 10 16
  echo
fi
[ -z "${BCM_BENCH_SWEEP_ONLY:-}" ] || exit 0
printf "%-10s %8s %10s %8s %10s %10s %12s %12s %14s %12s\n" build:case cells points sweeps "s/step" "setup s" "ns/pt/sweep" \
  "ns/swept pt" "us/cell detect" "bytes/cell"
builds=("$@")
cases=("125 10" "1000 3")
[ -f "$sample" ] && cases+=("dense1 20" "dense3 20" "dense6 20" "random1 5" "rtile1 5" "random3 5" "rtile3 5" "random6 5"
  "rtile6 5")
[ -n "${BCM_BENCH_RANKS_ONLY:-}" ] && cases=()
[ -n "${BCM_PAPER_ONLY:-}" ] && cases=()
for case in "${cases[@]}"; do
  read -r name steps <<< "$case"
  b=0
  for lmp in "${builds[@]}"; do
    b=$((b + 1))
    log=log.bench.$name.$b
    if [ "${name#dense}" != "$name" ] || [ "${name#random}" != "$name" ] || [ "${name#rtile}" != "$name" ]; then
      tiles=${name#dense} solver="order forward groups 20"
      [ "${name#random}" = "$name" ] || tiles=${name#random} solver="order random sweeps 3000"
      [ "${name#rtile}" = "$name" ] || tiles=${name#rtile} solver="order random/tile sweeps 3000"
      rm -rf "out.$name.$b"
      $lmp -in dense/in.load -var sample "$sample" -var tiles "$tiles" -var tiler dense/tile.py -var steps "$steps" \
        -var solver "$solver" -var out "out.$name.$b" -log "$log" -screen none
      row "$b:$name" $((1250 * tiles * tiles)) "$log"
    else
      $lmp -in in.bench -var ngrains "$name" -var steps "$steps" -log "$log" -screen none
      row "$b:$name" $((name * 10)) "$log"
    fi
  done
done
# the paper's sample from a restart file of the compaction's loading, each build in turn on 1
# and 2 ranks (BCM_PAPER="file upto": the file, written with -var restart, and the step to run to)
if [ -n "${BCM_PAPER:-}" ]; then
  read -r paper upto <<< "$BCM_PAPER"
  for np in 1 2; do
    b=0
    for lmp in "${builds[@]}"; do
      b=$((b + 1))
      out=out.paper.np$np.$b log=log.bench.paper.np$np.$b
      rm -rf "$out" && mkdir -p "$out"
      cp "$(dirname "$paper")/stage3.walls" "$(dirname "$paper")/stages.txt" "$out/"
      mpirun -np "$np" $lmp -in ../compaction/in.compaction -var N 1000 -var out "$out" -var resume "$paper" \
        -var slice "$upto" -log "$log" -screen none
      row "$b:paper$np" 10000 "$log"
    done
  done
fi
[ -z "${BCM_PAPER_ONLY:-}" ] || exit 0
[ -f "$sample" ] || exit 0
echo
echo "dense, 11,250 cells, 20 loading steps, build 1 on N ranks, swept in turn (gauss-seidel) or at once (jacobi)"
printf "%6s %-13s %10s %9s %8s %14s %14s\n" ranks coupling "s/step" speed-up sweeps "lid z (m)" "mean z (m)"
lmp=${builds[0]}
t1=""
for np in ${BCM_BENCH_RANKS:-1 2 4}; do
  couplings="gauss-seidel jacobi"
  [ "$np" -gt 1 ] || couplings="gauss-seidel"    # the same on one rank
  for coupling in $couplings; do
    log=log.bench.ranks.$np.$coupling
    rm -rf "out.dense3.np$np.$coupling"
    mpirun -np "$np" $lmp -in dense/in.load -var sample "$sample" -var tiles 3 -var tiler dense/tile.py -var steps 20 \
      -var solver "order forward groups 20 ranks $coupling" -var out "out.dense3.np$np.$coupling" -log "$log" -screen none
    line=$(awk -v np="$np" -v coupling="$coupling" -v t1="$t1" '
      /^ *Step/ {for (i = 1; i <= NF; i++) {if ($i == "f_nscd[24]") cz = i; if ($i == "v_zbar") cm = i}; next}
      cz && $1 ~ /^[0-9]+$/ {lid = $cz; zbar = $cm}
      /^Fix bcm\/nscd/ {for (i = 1; i <= NF; i++) {
          if ($i == "sweeps" && $(i+1) == "per") sweeps = $(i-1);
          if ($i == "step" && $(i-1) == "per" && $(i-2) == "time") tps = $(i+1)}}
      END {printf "%6d %-13s %10s %9.2f %8s %14s %14s\n", np, coupling, tps, (t1 == "" ? 1 : t1 / tps), sweeps, lid, zbar}' "$log")
    echo "$line"
    [ -n "$t1" ] || t1=$(echo "$line" | awk '{print $3}')    # one rank's time per step
  done
done
