/* BCM core: a grain cut into n_cl cells with disorder lambda (doc/Howto_bcm.rst, "Grains and cells").

   Seeds: a centroidal Voronoi tessellation (Lloyd) of the grain is the regular reference; then
   seed k is moved to s_k + lambda (y - s_k), y uniform in its own CVT cell. lambda = 0 keeps
   the CVT (regular, well-spread cells); lambda = 1 puts each seed anywhere in its CVT cell, the
   3D analogue of Moukarzel & Herrmann's random lattice (one random generator per lattice cell,
   the lattice cell being the CVT cell). Tessellations with slivers are redrawn. */
#ifndef BCM_CORE_GRAIN_CUTTER_H
#define BCM_CORE_GRAIN_CUTTER_H

#include "core/random.h"
#include "core/voronoi_cells.h"

#include <string>

namespace bcm {

struct CutOptions {
  int cells = 10;                    // n_cl
  double disorder = 0.25;            // lambda in [0, 1]
  int lloyd_max_iterations = 40;
  double lloyd_tolerance = 1.0e-3;   // largest seed move, relative to l = (V/n_cl)^(1/3)
  double min_cell_volume = 1.0e-3;   // relative to the grain volume
  double min_face_area = 1.0e-6;     // relative to l^2
  double min_seed_distance = 1.0e-3; // relative to l
  int max_attempts = 200;            // tessellations tried before giving up
};

struct CutGrain {
  Tessellation cells;                // cells.error set when no acceptable tessellation was found
  std::vector<Vec3> seeds;
  int attempts = 0;                  // tessellations rejected (degenerate or with slivers)
  int lloyd_iterations = 0;          // of the CVT used
};

CutGrain cut_grain(const Polyhedron &grain, const CutOptions &options, Rng &rng);

// Why a tessellation is not acceptable (empty: it is): a cell smaller than min_cell_volume or
// a face smaller than min_face_area.
std::string sliver(const Tessellation &t, double grain_volume, const CutOptions &options);

}    // namespace bcm

#endif
