#!/usr/bin/env bash
# Set up, build and run the examples on 2 MPI ranks; outputs land in each example's folder:
#   examples/cells      read/write a data file of cells, cells.png
#   examples/grains     create_grains: 1 grain and 20 grains as VTK files and PNG pictures
#   examples/diametral  one grain of 10 bonded cells crushed between plates: force.txt,
#                       force.png (plate force and lost bonds vs time), fragments.*.vtk
#   examples/compaction the paper's uniaxial compaction on 64 grains of 10 cells (minutes on
#                       2 cores, see the README): out/compaction.csv, the paper's Figs 2-6 as
#                       PNG, cells.*.vtk
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
lmp=$("$top/tools/build.sh" | tail -n 1)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=/usr/bin/python3

cd "$top/examples/cells"
mpirun -np 2 "$lmp" -in in.cells -log log.cells
echo "example: outputs in $top/examples/cells (cells.png, cells.out.data, cells.restart, cells.dump)"

cd "$top/examples/grains"
mpirun -np 2 "$lmp" -in in.grains -log log.grains
$py "$top/tools/bcm_render.py" grain1.vtk grain1_exploded.png --explode 0.6 \
  --title "one grain, 10 cells (exploded view)"
$py "$top/tools/bcm_render.py" grains20.vtk grains20.png --title "20 grains of 10 cells"
echo "example: outputs in $top/examples/grains (grain1.vtk, grains20.vtk, grains20.data, *.png)"

cd "$top/examples/diametral"
mpirun -np 2 "$lmp" -in in.diametral -log log.diametral
$py "$top/tools/plot_columns.py" force.txt force.png '2*1e6' 3 --xlabel "plate displacement (um)" \
  --ylabel "plate force (N)" --title "diametral compression at 0.01 m/s, C_t = C_s = 1 MPa"
$py "$top/tools/plot_columns.py" force.txt bonds.png '2*1e6' 4 5 --xlabel "plate displacement (um)" \
  --ylabel "bonds lost" --labels tension shear
$py peak.py force.txt | tee peak.txt
last=$(ls fragments.*.vtk | sort -t. -k2 -n | tail -n 1)
$py "$top/tools/bcm_render.py" "$last" fragments.png --title "fragments ($last)"
echo "example: outputs in $top/examples/diametral (force.txt, peak.txt, force.png, bonds.png, broken.txt, fragments.*.vtk)"

cd "$top/examples/compaction"
rm -rf out && mkdir -p out
mpirun -np 2 "$lmp" -in in.compaction -var out out -log out/log.compaction
$py plot.py out | tee out/summary.txt
first=$(ls out/cells.*.vtk | sort -t. -k2 -n | head -n 1)
last=$(ls out/cells.*.vtk | sort -t. -k2 -n | tail -n 1)
$py "$top/tools/bcm_render.py" "$first" out/sample_start.png --colour fragment --title "sigma_h = 0.01 C_t (cells by fragment)"
$py "$top/tools/bcm_render.py" "$last" out/sample_end.png --colour fragment --title "end of the ramp (cells by fragment)"
echo "example: outputs in $top/examples/compaction/out (compaction.csv, stages.txt, void_ratio.png, sizes.png, breakage.png, bonds.png, sample_start.png, sample_end.png, cells.*.vtk)"
