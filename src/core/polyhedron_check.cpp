#include "core/polyhedron_check.h"

#include "core/mass_properties.h"

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <cstdio>
#include <utility>

namespace bcm {

namespace {
std::string str(int i) { return std::to_string(i); }
std::string fmt_g(double x)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", x);
  return buf;
}
}    // namespace

std::string check_polyhedron(const Polyhedron &p, double tol)
{
  const int nv = int(p.vertices.size());
  const int nf = int(p.faces.size());
  if (nv < 4) return "it has " + str(nv) + " vertices (a polyhedron needs at least 4)";
  if (nf < 4) return "it has " + str(nf) + " faces (a polyhedron needs at least 4)";
  // finiteness and scale first: the tests below square and cube lengths
  double extent = 0.0;
  for (int i = 0; i < nv; ++i) {
    if (!p.vertices[i].allFinite()) return "vertex " + str(i + 1) + " has a coordinate that is not a finite number";
    extent = std::max(extent, p.vertices[i].cwiseAbs().maxCoeff());
  }
  if (extent > MAX_COORDINATE)
    return "its coordinates reach " + fmt_g(extent) + ", beyond the " + fmt_g(MAX_COORDINATE) +
        " this check handles (use smaller length units)";

  for (int f = 0; f < nf; ++f) {
    const auto &face = p.faces[f];
    if (face.size() < 3) return "face " + str(f + 1) + " has fewer than 3 vertices";
    std::set<int> seen;
    for (int v : face) {
      if (v < 0 || v >= nv) return "face " + str(f + 1) + " refers to vertex " + str(v + 1) + " of " + str(nv);
      if (!seen.insert(v).second) return "face " + str(f + 1) + " lists vertex " + str(v + 1) + " twice";
    }
  }

  // closed and consistently oriented: every directed edge once, and its reverse once
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < nf; ++f) {
    const auto &face = p.faces[f];
    for (std::size_t k = 0; k < face.size(); ++k) {
      const auto e = std::make_pair(face[k], face[(k + 1) % face.size()]);
      if (edges.count(e))
        return "edge " + str(e.first + 1) + "-" + str(e.second + 1) + " is used twice in the same direction (faces " +
            str(edges[e] + 1) + " and " + str(f + 1) + "): faces not consistently oriented or not a manifold";
      edges[e] = f;
    }
  }
  for (const auto &kv : edges) {
    const auto rev = std::make_pair(kv.first.second, kv.first.first);
    if (!edges.count(rev))
      return "edge " + str(kv.first.first + 1) + "-" + str(kv.first.second + 1) + " of face " +
          str(kv.second + 1) + " has no neighbour face: the shape is not closed";
  }

  double diam = 0.0;
  for (int i = 0; i < nv; ++i)
    for (int j = i + 1; j < nv; ++j) diam = std::max(diam, (p.vertices[i] - p.vertices[j]).norm());
  if (diam == 0.0) return "all its vertices coincide";
  if (diam < MIN_SIZE)
    return "its size " + fmt_g(diam) + " is below the " + fmt_g(MIN_SIZE) + " this check handles (use larger length units)";
  const double eps = tol * diam;
  for (const auto &kv : edges)
    if ((p.vertices[kv.first.first] - p.vertices[kv.first.second]).norm() <= eps)
      return "edge " + str(kv.first.first + 1) + "-" + str(kv.first.second + 1) + " of face " + str(kv.second + 1) +
          " has zero length (its two vertices coincide)";

  std::vector<Vec3> normal(nf), center(nf);
  for (int f = 0; f < nf; ++f) {
    const Vec3 a = face_area_vector(p, f);
    if (a.norm() <= eps * eps) return "face " + str(f + 1) + " has zero area";
    normal[f] = a.normalized();
    center[f] = face_center(p, f);
    for (int v : p.faces[f]) {
      const double d = std::abs(normal[f].dot(p.vertices[v] - center[f]));
      if (d > eps)
        return "face " + str(f + 1) + " is not planar: vertex " + str(v + 1) + " lies " + std::to_string(d) +
            " off its plane (tolerance " + std::to_string(eps) + ")";
    }
  }

  const MassProperties mp = mass_properties(p);
  if (std::abs(mp.volume) <= eps * eps * eps) return "its volume is zero";
  if (mp.volume < 0.0) return "its face normals point inward (volume " + std::to_string(mp.volume) + ")";

  for (int f = 0; f < nf; ++f)
    for (int v = 0; v < nv; ++v) {
      const double d = normal[f].dot(p.vertices[v] - center[f]);
      if (d > eps)
        return "it is not convex: vertex " + str(v + 1) + " lies " + std::to_string(d) + " outside the plane of face " +
            str(f + 1);
    }
  return "";
}

}    // namespace bcm
