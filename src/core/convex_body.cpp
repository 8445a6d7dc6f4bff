/* BCM core: a convex cell placed in the world. */
#include "core/convex_body.h"

#include <algorithm>
#include <array>
#include <limits>

namespace bcm {

ConvexBody convex_body(const Polyhedron &p, const Vec3 &center)
{
  ConvexBody c;
  c.vertices = p.vertices;
  c.faces = p.faces;
  c.center = center;
  c.radius = bounding_radius(p, center);
  const int nf = int(p.faces.size());
  c.normal.resize(nf);
  c.offset.resize(nf);
  c.area.resize(nf);
  // directed edges sorted by (min, max) vertex: each undirected edge appears twice, once per face
  std::vector<std::array<int, 4>> half;    // lo, hi, face, 1 if it runs lo->hi
  for (int f = 0; f < nf; ++f) {
    const Vec3 a = face_area_vector(p, f);
    c.area[f] = a.norm();
    c.normal[f] = a / c.area[f];
    c.offset[f] = c.normal[f].dot(face_center(p, f));
    const auto &fv = p.faces[f];
    for (std::size_t k = 0; k < fv.size(); ++k) {
      const int a = fv[k], b = fv[(k + 1) % fv.size()];
      half.push_back({std::min(a, b), std::max(a, b), f, a < b ? 1 : 0});
    }
  }
  std::sort(half.begin(), half.end());
  for (std::size_t k = 0; k + 1 < half.size(); k += 2) {
    const auto &h0 = half[k], &h1 = half[k + 1];
    const auto &fwd = h0[3] ? h0 : h1, &bwd = h0[3] ? h1 : h0;
    c.edges.push_back({fwd[0], fwd[1], fwd[2], bwd[2], c.vertices[fwd[1]] - c.vertices[fwd[0]],
                       c.normal[fwd[2]].cross(c.normal[bwd[2]])});
  }
  c.inradius = nf > 0 ? std::numeric_limits<double>::max() : -1.0;
  for (int f = 0; f < nf; ++f) c.inradius = std::min(c.inradius, c.offset[f] - c.normal[f].dot(center));
  return c;
}

void place(const ConvexBody &body, const Mat3 &R, const Vec3 &x, ConvexBody &out)
{
  const std::size_t nf = body.faces.size();
  out.faces.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) out.faces[f].assign(body.faces[f].begin(), body.faces[f].end());
  out.area.assign(body.area.begin(), body.area.end());
  out.vertices.resize(body.vertices.size());
  out.normal.resize(nf);
  out.offset.resize(nf);
  out.edges.resize(body.edges.size());
  move_placed(body, R, x, out);
}

void move_placed(const ConvexBody &body, const Mat3 &R, const Vec3 &x, ConvexBody &out)
{
  const std::size_t nv = body.vertices.size(), nf = body.faces.size(), ne = body.edges.size();
  for (std::size_t k = 0; k < nv; ++k) out.vertices[k] = R * body.vertices[k] + x;
  for (std::size_t f = 0; f < nf; ++f) {
    out.normal[f] = R * body.normal[f];
    out.offset[f] = body.offset[f] + out.normal[f].dot(x);
  }
  for (std::size_t k = 0; k < ne; ++k) {
    const ConvexBody::Edge &e = body.edges[k];
    out.edges[k] = {e.a, e.b, e.fa, e.fb, R * e.dir, R * e.arc};
  }
  out.center = R * body.center + x;
  out.radius = body.radius;
  out.inradius = body.inradius;
}

double depth_in(const ConvexBody &b, const Vec3 &x, double stop)
{
  double d = -std::numeric_limits<double>::max();
  for (std::size_t f = 0; f < b.normal.size() && d <= stop; ++f) d = std::max(d, b.normal[f].dot(x) - b.offset[f]);
  return d;
}

double vertex_travel(const Vec3 &x0, const Quat &q0, const Vec3 &x1, const Quat &q1, double r)
{
  const Quat turn = q1 * q0.conjugate();
  return (x1 - x0).norm() + 2.0 * r * turn.vec().norm() / turn.norm();
}

double memory_bytes(const ConvexBody &b)
{
  double bytes = double(sizeof(ConvexBody) + b.vertices.capacity() * sizeof(Vec3));
  bytes += double(b.faces.capacity() * sizeof(std::vector<int>));
  for (const auto &f : b.faces) bytes += double(f.capacity() * sizeof(int));
  bytes += double(b.normal.capacity() * sizeof(Vec3) + (b.offset.capacity() + b.area.capacity()) * sizeof(double));
  return bytes + double(b.edges.capacity() * sizeof(ConvexBody::Edge));
}

}    // namespace bcm
