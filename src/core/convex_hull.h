/* BCM core: convex hull of a point set as a polyhedron with polygonal faces. */
#ifndef BCM_CORE_CONVEX_HULL_H
#define BCM_CORE_CONVEX_HULL_H

#include "core/polyhedron.h"

namespace bcm {

// Convex hull (incremental, with CGAL's exact predicates): coplanar hull triangles are merged into one polygon
// and vertices in the middle of an edge are dropped, so a cube comes out with 6 square faces.
// Vertex coordinates are copies of input points. Throws std::invalid_argument when the points
// span no volume (fewer than 4, or all coplanar).
Polyhedron convex_hull(const std::vector<Vec3> &points);

}    // namespace bcm

#endif
