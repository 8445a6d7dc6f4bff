#!/usr/bin/env bash
# The crushing force of the diametral test over C_t = C_s = 0.1, 1 and 10 MPa, with the time step
# scaled as C_t^(-1/2) and the plate velocity as C_t^(1/2): the peak over C_t d^2 is one number.
# Then over the grain's make at C_t = 1 MPa: n_cl = 5, 10, 20 cells (disorder 0.25) and
# disorder lambda = 0, 0.25, 0.5 (10 cells), three grains (seeds) each, on one rank; writes
# shapes.txt and shapes.png (sweep.py).
#   examples/diametral/sweep.sh [lmp] [ranks]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$("$here/../../tools/build.sh" | tail -n 1)}
np=${2:-2}
py=/usr/bin/python3    # Debian's, with matplotlib
for ct in 1e5 1e6 1e7; do
  dir="$here/sweep_ct$ct"
  mkdir -p "$dir" && cd "$dir"
  mpirun -np "$np" "$lmp" -in "$here/in.diametral" -var ct $ct -log log.diametral -screen none
  peak=$($py "$here/peak.py" force.txt)
  force=$(echo "$peak" | awk '{print $4}')
  echo "C_t = $ct Pa: F_peak / (C_t d^2) = $($py -c "print(f'{$force / ($ct * 1e-6):.4f}')"); $peak"
done
out="$here/shapes.txt"
echo "# ncl lambda seed F_peak/(C_t d^2) lost_tension_to_peak lost_shear_to_peak bonds steps_unconverged largest_F/(C S)_to_peak" > "$out"
for make in "5 0.25" "10 0.25" "20 0.25" "10 0" "10 0.5"; do
  set -- $make
  for seed in 2017 2018 2019; do
    dir="$here/sweep_ncl$1_lambda$2_seed$seed"
    mkdir -p "$dir" && cd "$dir"
    "$lmp" -in "$here/in.diametral" -var ncl "$1" -var lambda "$2" -var seed $seed -log log.diametral -screen none
    $py - "$here" "$1" "$2" $seed >> "$out" <<'PY'
import sys
sys.path.insert(0, sys.argv.pop(1))
from peak import read, crushing_peak
peak = crushing_peak(read('force.txt'))
log = open('log.diametral').read().split('\n')
nb0 = [l for l in log if l.startswith('bonds: N_b0')][0].split()[3].rstrip(',')
fix = [l.split() for l in log if l.startswith('Fix bcm/nscd')][-1]
unconverged = fix[fix.index('not') - 1]
# the bonds lost up to the peak, and how far past its strength each was when it broke
dt = float([l.split()[1] for l in log if l.startswith('timestep')][-1])
ratios = [float(l.split()[8]) for l in open('broken.txt') if l.strip() and not l.startswith('#')
          and int(l.split()[0]) * dt <= peak[0] + 1e-12]
print(*sys.argv[1:], f'{peak[2] / (1e6 * 1e-6):.4f}', int(peak[3]), int(peak[4]), nb0, unconverged,
      f'{max(ratios, default=0.0):.3f}')
PY
    tail -n 1 "$out"
  done
done
$py "$here/sweep.py" "$out" "$here/shapes.png"
