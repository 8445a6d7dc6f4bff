/* BCM core: a few exact convex polyhedra (tests, examples, wall-free sanity checks). */
#ifndef BCM_CORE_PRIMITIVES_H
#define BCM_CORE_PRIMITIVES_H

#include "core/polyhedron.h"

namespace bcm {

Polyhedron make_box(double a, double b, double c);        // centred at the origin, edges a,b,c
Polyhedron make_regular_tetrahedron(double edge);          // centroid at the origin
Polyhedron make_octahedron(double r);                      // vertices at +-r on each axis

}    // namespace bcm

#endif
