/* BCM core: the points of a bonded face. */
#include "core/bond_face.h"

#include <vector>

namespace bcm {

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
    // b's vertex nearest to it: the same vertex of the tessellation
    const Vec3 &xa = a.vertices[c.va[k]];
    int w = b.faces[fb][0];
    for (int u : b.faces[fb])
      if ((b.vertices[u] - xa).squaredNorm() < (b.vertices[w] - xa).squaredNorm()) w = u;
    c.vb[k] = w;
  }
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
