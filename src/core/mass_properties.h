/* BCM core: volume, centroid and inertia of a polyhedron by tetrahedral decomposition. */
#ifndef BCM_CORE_MASS_PROPERTIES_H
#define BCM_CORE_MASS_PROPERTIES_H

#include "core/polyhedron.h"

namespace bcm {

struct MassProperties {
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();    // about the centroid, for unit density
};

// Exact for any closed polyhedron with consistently oriented planar faces:
// each face is fanned into triangles, each triangle closed into a tetrahedron with a reference
// point; signed volumes make the decomposition valid for any reference point.
MassProperties mass_properties(const Polyhedron &p);

// Principal frame of a symmetric inertia tensor: moments ascending and the rotation q with
// lab = q * body. The frame is made a function of the tensor alone where the moments are
// distinct (right-handed, largest component of the first two axes positive, w >= 0), so that a
// tensor recomputed after a write_data/read_data round trip gives back the same orientation.
struct PrincipalAxes {
  Vec3 moments;
  Quat rotation;
};
PrincipalAxes principal_axes(const Mat3 &inertia);

}    // namespace bcm

#endif
