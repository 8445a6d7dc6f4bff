/* BCM core: the Voronoi cells of a set of seeds, clipped to a convex grain (doc/Howto_bcm.rst, "Grains and cells").
   Each cell is the grain cut by the bisector half-spaces of its seed. Every vertex is named by
   the sites (seeds and grain faces) it is equidistant from / lies on, and its coordinates are
   computed once from that name, so two cells that share a face share it bit for bit. */
#ifndef BCM_CORE_VORONOI_CELLS_H
#define BCM_CORE_VORONOI_CELLS_H

#include "core/polyhedron.h"

#include <string>
#include <vector>

namespace bcm {

struct VoronoiCell {
  Polyhedron shape;               // same frame as the grain
  std::vector<int> neighbor;      // per face: the cell on its other side, or -1 on the grain surface
  std::vector<int> vertex_id;     // per vertex: its id in the tessellation (equal ids = same point)
};

struct Tessellation {
  std::vector<VoronoiCell> cells;    // cell k belongs to seed k
  std::string error;                 // empty, or why no tessellation was made (degenerate seeds)
};

// `grain` must be convex with no two coplanar faces; the seeds must lie inside it. A vertex
// closer than `degenerate` (relative to the mean seed spacing) to a bisector plane it does not
// define means four seeds are nearly co-spherical there: no tessellation is made (the caller
// redraws the seeds) rather than cells with unreliable topology.
Tessellation voronoi_cells(const Polyhedron &grain, const std::vector<Vec3> &seeds, double degenerate = 1.0e-9);

// The tessellation's shared faces: cell a's face fa and cell b's face fb, a < b.
struct SharedFace {
  int a, fa, b, fb;
};
std::vector<SharedFace> shared_faces(const Tessellation &t);

}    // namespace bcm

#endif
