/* BCM core: the points that carry a bond, at the corners of the face two cells share
   (doc/Howto_bcm.rst, "Bonds"): at most 4 of the face's vertices, each with its gap to the
   other cell's face plane. */
#ifndef BCM_CORE_BOND_FACE_H
#define BCM_CORE_BOND_FACE_H

#include "core/polyhedron_contact.h"

namespace bcm {

struct BondFace {
  ContactManifold points;        // normal from a to b, points midway between the two planes
  Vec3 center = Vec3::Zero();    // mean of the points
  double area = 0.0;             // area of the face (on a)
};

// face fa of a, glued to face fb of b
BondFace bond_face(const ConvexBody &a, int fa, const ConvexBody &b, int fb);

}    // namespace bcm

#endif
