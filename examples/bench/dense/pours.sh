#!/usr/bin/env bash
# The scatter of the pour (in.dense's deposition): the same pour at eight tolerances within 4% of
# 1e-4, on each rank count, each then gone on with until the pile is at rest (in.dense's settle,
# 4000 more steps); prints each pour's mean cell height at the end of in.dense's deposition and at
# rest (and what summarize.py says of its bonds and convergence), then per rank count the mean,
# standard deviation and range of both heights (doc/Howto_bcm.rst, "Dense benchmark").
#   examples/bench/dense/pours.sh [lmp] [ranks...]     (default: 1 2 4; about 5 hours on 2 cores)
# BCM_POUR_STEPS and BCM_SETTLE_STEPS shorten the pours and their settling (a check of the
# script, not of the scatter; BCM_SETTLE_STEPS=0 leaves the settling out); BCM_POUR_TOLS
# gives other tolerances, e.g. "2.88e-5 2.91e-5 2.94e-5 2.97e-5 3e-5 3.03e-5 3.06e-5 3.09e-5";
# BCM_POUR_ORDER the sweep order (fix bcm/nscd order): random, the default, where 1, 2 and 4
# ranks come to rest at the same height; forward, in.dense's, where 2 and 4 ranks do not; alternate,
# random/cell.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$("$here/../../../tools/build.sh" | tail -n 1)}
shift || true
ranks=${*:-1 2 4}
cd "$here"
tols=${BCM_POUR_TOLS:-"0.96e-4 0.97e-4 0.98e-4 0.99e-4 1e-4 1.01e-4 1.02e-4 1.03e-4"}
settle=${BCM_SETTLE_STEPS:-4000}
order=${BCM_POUR_ORDER:-random}
tag=""    # in the output folders' names: the order, where it is not the default
[ "$order" = random ] || tag="${order//\//_}_"
spread() {    # label heights...: their mean, standard deviation and range
  echo "${@:2}" | awk -v label="$1" '{n = NF; for (i = 1; i <= n; i++) {s += $i; if (i == 1 || $i < lo) lo = $i; if (i == 1 || $i > hi) hi = $i}
    m = s / n; for (i = 1; i <= n; i++) v += ($i - m)^2
    printf "%s: mean %.6g m, sd %.3g m, range %.2f%% of the mean (%d pours)\n", label, m, sqrt(v / (n - 1)), 100 * (hi - lo) / m, n}'
}
for np in $ranks; do
  heights="" rest=""
  for tol in $tols; do
    out="pour_${tag}np${np}_tol$tol"
    rm -rf "$out" && mkdir -p "$out"
    mpirun -np "$np" $lmp -in in.dense -var out "$out" -var ramp 0 -var deposit "${BCM_POUR_STEPS:-6000}" \
      -var settle "$settle" -var solver "order $order groups 20 sweeps 4000 tol $tol" -log "$out/log.lammps" -screen none
    h=$(awk '/^mean height/ {print $3}' "$out/summary")
    heights="$heights $h"
    echo "$np ranks, order $order, tol $tol: mean cell height $h m"
    python3 summarize.py "$out" | grep -E "deposition:|deepest" | sed 's/^ */    /'
    [ "$settle" -gt 0 ] || continue
    rest="$rest $(awk '/^at rest:/ {print $5}' "$out/summary")"
    echo "    $settle steps later, $(grep '^at rest:' "$out/summary")"
  done
  spread "$np ranks, end of the deposition" $heights
  [ -z "$rest" ] || spread "$np ranks, at rest" $rest
done
