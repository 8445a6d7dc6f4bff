/* BCM core: the points that carry a bond, at the corners of the face two cells share
   (doc/Howto_bcm.rst, "Bonds"): at most 4 of the face's vertices, each paired with the
   coincident vertex of the other cell's face; their separation is the bond's opening since the
   faces were glued. */
#ifndef BCM_CORE_BOND_FACE_H
#define BCM_CORE_BOND_FACE_H

#include "core/polyhedron_contact.h"

namespace bcm {

struct BondFace {
  ContactManifold points;        // normal from a to b, each point midway between its pair of vertices
  Vec3 opening[4];               // per point: b's vertex minus a's
  Vec3 center = Vec3::Zero();    // mean of the points
  double area = 0.0;             // area of the face (on a)
};

// face fa of a, glued to face fb of b
BondFace bond_face(const ConvexBody &a, int fa, const ConvexBody &b, int fb);

}    // namespace bcm

#endif
