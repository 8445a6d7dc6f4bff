/* BCM core: the points of a bonded face. */
#include "core/bond_face.h"

#include <vector>

namespace bcm {

BondFace bond_face(const ConvexBody &a, int fa, const ConvexBody &b, int fb)
{
  BondFace f;
  const Vec3 n = a.normal[fa];
  f.points.normal = n;
  f.points.kind = ContactManifold::FACE_A;
  thread_local std::vector<ContactPoint> pts;    // kept from call to call: no allocation per bond
  pts.clear();
  for (int v : a.faces[fa]) {
    const Vec3 &x = a.vertices[v];
    const double g = b.normal[fb].dot(x) - b.offset[fb];    // distance to b's face plane
    pts.push_back({x + 0.5 * g * n, g});
  }
  const int np = reduce_to_four(pts.data(), int(pts.size()), n);
  f.points.npoints = np;
  for (int k = 0; k < np; k++) {
    const Vec3 xa = pts[k].x - 0.5 * pts[k].gap * n;
    // b's vertex nearest to it: the same vertex of the tessellation
    Vec3 xb = b.vertices[b.faces[fb][0]];
    for (int v : b.faces[fb])
      if ((b.vertices[v] - xa).squaredNorm() < (xb - xa).squaredNorm()) xb = b.vertices[v];
    f.opening[k] = xb - xa;
    f.points.points[k] = {0.5 * (xa + xb), n.dot(xb - xa)};
    f.center += f.points.points[k].x / np;
  }
  f.area = a.area[fa];
  return f;
}

}    // namespace bcm
