/* BCM core: a convex cell placed in the world, with what contact detection needs: face planes
   and edges with their two faces (for the Gauss-map test of edge pairs, doc/Howto_bcm.rst, "Contact detection"). */
#ifndef BCM_CORE_CONVEX_BODY_H
#define BCM_CORE_CONVEX_BODY_H

#include "core/polyhedron.h"

#include <limits>

namespace bcm {

struct ConvexBody {
  struct Edge {
    int a, b;      // vertices
    int fa, fb;    // the face where the edge runs a->b, the face where it runs b->a
    Vec3 dir;      // vertices[b] - vertices[a]
    Vec3 arc;      // normal[fa] x normal[fb]: the plane of the edge's arc on the Gauss map
  };
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;
  std::vector<Vec3> normal;      // outward unit normal per face
  std::vector<double> offset;    // plane: normal . x = offset
  std::vector<double> area;      // per face
  std::vector<Edge> edges;
  Vec3 center = Vec3::Zero();    // centroid (a point inside)
  double radius = 0.0;           // bounding radius about center
  double inradius = -1.0;        // of the largest ball about center inside; < 0: center outside
};

// bytes held by b's arrays, itself included
double memory_bytes(const ConvexBody &b);

// the largest signed distance of x to b's face planes: < 0 inside b (minus the depth), else a
// lower bound of the distance to b; or, as soon as it is known to exceed `stop`, a value above it
double depth_in(const ConvexBody &b, const Vec3 &x, double stop = std::numeric_limits<double>::max());

// `shape` in the world frame; `center` a point inside it (the cell's centroid)
ConvexBody convex_body(const Polyhedron &shape, const Vec3 &center);

// `body` (built in its body frame, centred on the origin) turned by R and moved to x: the same as
// convex_body of the placed shape, up to rounding, without rebuilding its faces and edges; out's
// arrays are reused, so that placing every cell at every step allocates nothing
void place(const ConvexBody &body, const Mat3 &R, const Vec3 &x, ConvexBody &out);

// `out`, placed from `body` before, turned by R and moved to x: the same as place, computing
// only what moves (its faces' vertex lists and areas are body's already)
void move_placed(const ConvexBody &body, const Mat3 &R, const Vec3 &x, ConvexBody &out);

// the farthest a vertex of a body of bounding radius r about x moves when the body goes from
// (x0, q0) to (x1, q1), unit quaternions: |x1 - x0| + 2 r sin(theta / 2), theta the turn between
// the two (from the turn's vector part, exact to rounding for small turns)
double vertex_travel(const Vec3 &x0, const Quat &q0, const Vec3 &x1, const Quat &q1, double r);

}    // namespace bcm

#endif
