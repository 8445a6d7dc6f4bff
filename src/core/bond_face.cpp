/* BCM core: the points of a bonded face. */
#include "core/bond_face.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace bcm {

namespace {
// b's vertex of the same tessellation vertex as each corner of a. The two faces are the same
// polygon, run the other way round (both cells' faces turn outwards): of the n ways of laying
// one on the other in that order, the one that brings all the vertices closest. A face opened
// or slid by more than its shortest edge (a Voronoi face can have edges of 1e-4 of its size)
// still pairs as it was glued, where the vertex of b nearest to each corner may not; faces of
// other vertex counts pair that way.
void pair_corners(const ConvexBody &a, int fa, const ConvexBody &b, int fb, BondCorners &c)
{
  const std::vector<int> &pa = a.faces[fa], &pb = b.faces[fb];
  const int n = int(pa.size());
  if (int(pb.size()) != n) {
    for (int k = 0; k < c.npoints; k++) {
      const Vec3 &xa = a.vertices[c.va[k]];
      int w = pb[0];
      for (int u : pb)
        if ((b.vertices[u] - xa).squaredNorm() < (b.vertices[w] - xa).squaredNorm()) w = u;
      c.vb[k] = w;
    }
    return;
  }
  // vertex q of a's face on vertex (o - q) mod n of b's
  const auto on_b = [n](int o, int q) { return (o - q + n) % n; };    // o, q in [0, n)
  double best = std::numeric_limits<double>::max();
  int best_o = 0;
  for (int o = 0; o < n; o++) {
    double d2 = 0.0;
    for (int q = 0; q < n && d2 < best; q++) d2 += (b.vertices[pb[on_b(o, q)]] - a.vertices[pa[q]]).squaredNorm();
    if (d2 < best) best = d2, best_o = o;
  }
  for (int k = 0; k < c.npoints; k++) {
    const int q = int(std::find(pa.begin(), pa.end(), c.va[k]) - pa.begin());
    c.vb[k] = pb[on_b(best_o, q)];
  }
}
}    // namespace

BondCorners bond_corners(const ConvexBody &a, int fa, const ConvexBody &b, int fb, const ConvexBody *a_frame)
{
  BondCorners c;
  c.fa = fa;
  c.fb = fb;
  const ConvexBody &chooser = a_frame ? *a_frame : a;    // the same vertices, faces and order
  const std::vector<int> &face = chooser.faces[fa];
  // with every gap 0, reduce_to_four chooses by the face's shape alone
  thread_local std::vector<ContactPoint> pts;    // kept from call to call: no allocation per bond
  pts.clear();
  for (int v : face) pts.push_back({chooser.vertices[v], 0.0});
  c.npoints = reduce_to_four(pts.data(), int(pts.size()), chooser.normal[fa]);
  for (int k = 0; k < c.npoints; k++) {
    // a kept point is one of the face's vertices, copied bit for bit
    for (int v : face)
      if (chooser.vertices[v] == pts[k].x) c.va[k] = v;
  }
  pair_corners(a, fa, b, fb, c);
  return c;
}

BondFace bond_face(const ConvexBody &a, const ConvexBody &b, const BondCorners &c)
{
  BondFace f;
  const Vec3 n = a.normal[c.fa];
  f.points.normal = n;
  f.points.kind = ContactManifold::FACE_A;
  f.points.npoints = c.npoints;
  for (int k = 0; k < c.npoints; k++) {
    const Vec3 &xa = a.vertices[c.va[k]], &xb = b.vertices[c.vb[k]];
    f.opening[k] = xb - xa;
    f.points.points[k] = {0.5 * (xa + xb), n.dot(xb - xa)};
    f.center += f.points.points[k].x / c.npoints;
  }
  f.area = a.area[c.fa];
  return f;
}

}    // namespace bcm
