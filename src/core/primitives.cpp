#include "core/primitives.h"

#include <cmath>

namespace bcm {

Polyhedron make_box(double a, double b, double c)
{
  Polyhedron p;
  for (int k = 0; k < 8; ++k)
    p.vertices.emplace_back((k & 1 ? 0.5 : -0.5) * a, (k & 2 ? 0.5 : -0.5) * b, (k & 4 ? 0.5 : -0.5) * c);
  // counter-clockwise seen from outside
  p.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return p;
}

Polyhedron make_regular_tetrahedron(double edge)
{
  // alternate corners of a cube of side edge/sqrt(2)
  const double h = edge / (2.0 * std::sqrt(2.0));
  Polyhedron p;
  p.vertices = {Vec3(h, h, h), Vec3(h, -h, -h), Vec3(-h, h, -h), Vec3(-h, -h, h)};
  p.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return p;
}

Polyhedron make_octahedron(double r)
{
  Polyhedron p;
  p.vertices = {Vec3(r, 0, 0), Vec3(-r, 0, 0), Vec3(0, r, 0), Vec3(0, -r, 0), Vec3(0, 0, r), Vec3(0, 0, -r)};
  p.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return p;
}

}    // namespace bcm
