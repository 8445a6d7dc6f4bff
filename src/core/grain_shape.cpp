/* BCM core: parent grain shapes. */
#include "core/grain_shape.h"

#include "core/convex_hull.h"
#include "core/mass_properties.h"

#include <stdexcept>

namespace bcm {

Polyhedron random_sphere_hull(int n_v, double diameter, Rng &rng)
{
  if (n_v < 4) throw std::invalid_argument("a grain needs at least 4 vertices");
  std::vector<Vec3> points;
  for (int k = 0; k < n_v; ++k) points.push_back(0.5 * diameter * unit_vector(rng));
  return convex_hull(points);
}

Polyhedron scaled_to_diameter(const Polyhedron &p, double diameter)
{
  const Vec3 c = mass_properties(p).centroid;
  const double s = diameter / (2.0 * bounding_radius(p, c));
  Polyhedron out = p;
  for (Vec3 &v : out.vertices) v = s * (v - c);
  return out;
}

bool contains(const Polyhedron &p, const Vec3 &x, double tol)
{
  for (int f = 0; f < int(p.faces.size()); ++f)
    if (face_normal(p, f).dot(x - p.vertices[p.faces[f][0]]) > tol) return false;
  return true;
}

Vec3 random_point_inside(const Polyhedron &p, Rng &rng)
{
  Vec3 lo = p.vertices[0], hi = lo;
  for (const Vec3 &v : p.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  // a convex body fills a fair share of its box: a million misses means no inside at all
  for (int tries = 0; tries < 1000000; ++tries) {
    const Vec3 x(uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()), uniform(rng, lo.z(), hi.z()));
    if (contains(p, x)) return x;
  }
  throw std::invalid_argument("no point found inside the grain: its shape has no volume");
}

}    // namespace bcm
