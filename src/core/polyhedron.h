/* BCM core: the convex polyhedron every cell and grain is made of.
   Plain C++ over Eigen, no LAMMPS: unit-tested on its own (unittest/core). */
#ifndef BCM_CORE_POLYHEDRON_H
#define BCM_CORE_POLYHEDRON_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace bcm {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// A closed convex polyhedron: vertices and polygonal faces, each face listing vertex indices
// counter-clockwise seen from outside (so the right-hand normal points out).
struct Polyhedron {
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;
};

// Area-weighted outward normal of a polygon (Newell's method): |result| = area.
inline Vec3 face_area_vector(const Polyhedron &p, int f)
{
  const auto &face = p.faces[f];
  Vec3 a = Vec3::Zero();
  const Vec3 &o = p.vertices[face[0]];
  for (std::size_t k = 1; k + 1 < face.size(); ++k)
    a += (p.vertices[face[k]] - o).cross(p.vertices[face[k + 1]] - o);
  return 0.5 * a;
}

inline double face_area(const Polyhedron &p, int f) { return face_area_vector(p, f).norm(); }

inline Vec3 face_normal(const Polyhedron &p, int f) { return face_area_vector(p, f).normalized(); }

// Mean of a face's vertices: a point inside the (convex) face polygon.
inline Vec3 face_center(const Polyhedron &p, int f)
{
  Vec3 c = Vec3::Zero();
  for (int v : p.faces[f]) c += p.vertices[v];
  return c / double(p.faces[f].size());
}

// Support function h(d) = max_v d.v and the vertex attaining it.
inline int support_vertex(const Polyhedron &p, const Vec3 &d)
{
  int best = 0;
  double hmax = d.dot(p.vertices[0]);
  for (std::size_t i = 1; i < p.vertices.size(); ++i) {
    const double h = d.dot(p.vertices[i]);
    if (h > hmax) { hmax = h; best = int(i); }
  }
  return best;
}

inline double support(const Polyhedron &p, const Vec3 &d) { return d.dot(p.vertices[support_vertex(p, d)]); }

// Radius of the smallest ball about `center` that holds every vertex.
inline double bounding_radius(const Polyhedron &p, const Vec3 &center)
{
  double r2 = 0.0;
  for (const Vec3 &v : p.vertices) r2 = std::max(r2, (v - center).squaredNorm());
  return std::sqrt(r2);
}

// Rigid transform: x_lab = q * x_body + position.
inline Polyhedron transformed(const Polyhedron &p, const Quat &q, const Vec3 &position)
{
  Polyhedron out = p;
  const Mat3 r = q.normalized().toRotationMatrix();
  for (Vec3 &v : out.vertices) v = r * v + position;
  return out;
}

}    // namespace bcm

#endif
