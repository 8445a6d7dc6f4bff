/* BCM core: is a vertex/face description a valid closed convex polyhedron? */
#ifndef BCM_CORE_POLYHEDRON_CHECK_H
#define BCM_CORE_POLYHEDRON_CHECK_H

#include "core/polyhedron.h"

#include <string>

namespace bcm {

// Returns an empty string for a valid shape, else what is wrong, in words fit for an error
// message. `tol` is relative to the shape's diameter; it bounds the distance of a vertex from
// its face's plane (planarity) and the distance a vertex may stand outside any face plane
// (convexity).
// Coordinates are first checked finite and within MAX_COORDINATE, the size at least MIN_SIZE,
// so that squared and cubed lengths neither overflow nor underflow.
constexpr double MAX_COORDINATE = 1.0e80, MIN_SIZE = 1.0e-80;
std::string check_polyhedron(const Polyhedron &p, double tol = 1.0e-6);

}    // namespace bcm

#endif
