/* BCM core: parent grain shapes (doc/Howto_bcm.rst, "Grains and cells"). */
#ifndef BCM_CORE_GRAIN_SHAPE_H
#define BCM_CORE_GRAIN_SHAPE_H

#include "core/polyhedron.h"
#include "core/random.h"

namespace bcm {

// Convex hull of n_v points drawn uniformly on the sphere of the given diameter about the
// origin (LMGC90's rigidPolyhedron 'random' generator). n_v >= 4.
Polyhedron random_sphere_hull(int n_v, double diameter, Rng &rng);

// The shape scaled about its centroid so that its bounding sphere (about the centroid) has
// the given diameter, and moved so that its centroid is at the origin.
Polyhedron scaled_to_diameter(const Polyhedron &p, double diameter);

// True when x is inside or on every face plane of convex p (within tol, a length).
bool contains(const Polyhedron &p, const Vec3 &x, double tol = 0.0);

// A point uniform in convex p (rejection from its bounding box).
Vec3 random_point_inside(const Polyhedron &p, Rng &rng);

}    // namespace bcm

#endif
