/* BCM core: the points that carry a bond, at the corners of the face two cells share
   (doc/Howto_bcm.rst, "Bonds"): at most 4 of the face's vertices, each paired with the
   coincident vertex of the other cell's face; their separation is the bond's opening since the
   faces were glued. Which corners carry it depends on the face's shape only, so it is found once
   per bond (bond_corners) and the same springs stand at every step (bond_face). */
#ifndef BCM_CORE_BOND_FACE_H
#define BCM_CORE_BOND_FACE_H

#include "core/polyhedron_contact.h"

namespace bcm {

struct BondCorners {
  int fa = -1, fb = -1;    // the shared face on a, and on b
  int npoints = 0;
  int va[4] = {}, vb[4] = {};    // corner k: a vertex of face fa, the coincident vertex of b
};

struct BondFace {
  ContactManifold points;        // normal from a to b, each point midway between its pair of vertices
  Vec3 opening[4];               // per point: b's vertex minus a's
  Vec3 center = Vec3::Zero();    // mean of the points
  double area = 0.0;             // area of the face (on a)
};

// face fa of a, glued to face fb of b: at most 4 corners of fa spanning the largest area (the
// gaps play no part), each with the vertex of b's face laid on it (bond_face.cpp). The corners
// are chosen on a_frame, a in its body frame, if given: round-off in a's pose can tip a near
// tie between two choices, and the choice must not depend on when it is made
BondCorners bond_corners(const ConvexBody &a, int fa, const ConvexBody &b, int fb, const ConvexBody *a_frame = nullptr);

// the bond's points with a and b where they are now
BondFace bond_face(const ConvexBody &a, const ConvexBody &b, const BondCorners &corners);

}    // namespace bcm

#endif
