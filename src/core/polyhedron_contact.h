/* BCM core: contact points between two convex cells, and between a cell and a plane
   (doc/Howto_bcm.rst, "Contact detection"): separating axes (face normals of both, edge pairs that form a face of
   the Minkowski difference), then clipping of the incident face by the reference face. At most
   4 points, each with its own gap along the contact normal. */
#ifndef BCM_CORE_POLYHEDRON_CONTACT_H
#define BCM_CORE_POLYHEDRON_CONTACT_H

#include "core/convex_body.h"

#include <cstdint>
#include <limits>

namespace bcm {

struct ContactPoint {
  Vec3 x;        // midway between the two surfaces
  double gap;    // > 0 apart, < 0 interpenetrating, along the normal
};

struct ContactManifold {
  static constexpr int MAXPOINTS = 16;
  Vec3 normal = Vec3::Zero();        // unit, from A to B
  int npoints = 0;
  ContactPoint points[MAXPOINTS];
  enum Kind { FACE_A, FACE_B, EDGE_EDGE, PLANE } kind = FACE_A;
};

// What separated two cells by more than the alert distance: a face of A or of B, or an edge
// pair whose Gauss-map arcs cross (i, j: indices into the bodies' faces or edges). face_a and
// face_b are the faces of A and B that came nearest to separating them at the last test that
// got past both face searches: collide tries them first, which changes its cost, not its result.
struct SeparatingFeature {
  enum Kind : std::int8_t { NONE, FACE_A, FACE_B, EDGES } kind = NONE;
  int i = -1, j = -1;
  std::int16_t face_a = -1, face_b = -1;    // a pair is kept per neighbour pair: kept small
};

// What a pair's tests carry over from one to the next to leave out searches (doc/Howto_bcm.rst,
// "Contact detection"). travel and travel_of_a are the caller's: how far the vertices of B can
// have moved in A's frame, and those of A in B's frame, since the first test, summed from test
// to test (vertex_travel of each cell's pose in the other's frame). The rest is collide's, each
// a bound at a test less the travel then, so that plus the travel of a later test it is a bound
// then: less_travel of the cells' separation along every axis (their distance apart, or minus
// their depth of interpenetration), where it lies below what an edge pair must pass to be used,
// the edge search is left out (edges_used); other_faces_a of the separation along A's faces but
// the feature's face_a (less travel), where the latter's separation lies above it, the search
// of A's faces is left out; other_faces_b likewise for B's (less travel_of_a).
struct SeparationBound {
  static constexpr double NONE = std::numeric_limits<double>::infinity();
  double travel = 0.0, travel_of_a = 0.0;
  double less_travel = NONE, other_faces_a = NONE, other_faces_b = NONE;
  bool edges_used = false;
  int faces_used = 0;    // A's or B's face search left out at the last test: 0, 1 or 2
};

// Points of A and B closer than `alert` (a distance); false when none. On a false return,
// `separating` (may be null) is the face or edge pair that separated them (NONE when it was the
// bounding spheres, or when the clipped faces gave no point within alert).
// With `bound` (may be null), the pair's separation bound is kept and used: the answer is the
// same with or without it, bit for bit; only its cost changes.
bool collide(const ConvexBody &a, const ConvexBody &b, double alert, ContactManifold &m,
             SeparatingFeature *separating = nullptr, SeparationBound *bound = nullptr);

// Whether feature f still separates A and B by more than alert, by the test collide makes of
// it: when true, collide would return false. The feature that separated two cells at one step
// rejects the pair at the next one at the cost of one face or edge pair (doc/Howto_bcm.rst,
// "Contact detection").
bool still_separated(const ConvexBody &a, const ConvexBody &b, const SeparatingFeature &f, double alert);

// Cell b against the plane {x : normal . x = offset} whose normal points toward the cell: every
// vertex within the alert distance (the MAXPOINTS deepest): a flat wall has no face to clip,
// and a vertex left out could sink into it while the cell rocks.
bool plane_contact(const Vec3 &normal, double offset, const ConvexBody &b, double alert, ContactManifold &m);

// Keep at most 4 of n points (the deepest, then those spanning the largest area); in place.
int reduce_to_four(ContactPoint *p, int n, const Vec3 &normal);

}    // namespace bcm

#endif
