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
  std::vector<ContactPoint> pts;
  for (int v : a.faces[fa]) {
    const Vec3 &x = a.vertices[v];
    const double g = b.normal[fb].dot(x) - b.offset[fb];    // distance to b's face plane
    pts.push_back({x + 0.5 * g * n, g});
  }
  const int np = reduce_to_four(pts.data(), int(pts.size()), n);
  f.points.npoints = np;
  for (int k = 0; k < np; k++) {
    f.points.points[k] = pts[k];
    f.center += pts[k].x / np;
  }
  f.area = a.area[fa];
  return f;
}

}    // namespace bcm
