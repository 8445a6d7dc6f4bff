#include "core/convex_hull.h"

// Only CGAL's kernel and exact predicates (LGPL-3.0-or-later) are used here; the hull itself
// is a plain incremental construction, so no GPL-3.0 CGAL package enters LAMMPS (GPL-2.0).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <stdexcept>

namespace bcm {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Tri = std::array<int, 3>;    // counter-clockwise seen from outside
using Edge = std::pair<int, int>;

int find_root(std::vector<int> &parent, int i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// directed edge -> triangle holding it
std::map<Edge, int> edge_map(const std::vector<Tri> &tris)
{
  std::map<Edge, int> m;
  for (int t = 0; t < int(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) m[{tris[t][k], tris[t][(k + 1) % 3]}] = t;
  return m;
}

// incremental hull: a point sees a face when it lies strictly on its outer side (exact
// orientation test); seen faces are replaced by a fan from the point to the horizon
std::vector<Tri> hull_triangles(const std::vector<Point> &pts)
{
  const int n = int(pts.size());
  int i1 = -1, i2 = -1, i3 = -1;
  for (int i = 1; i < n && i1 < 0; ++i)
    if (pts[i] != pts[0]) i1 = i;
  if (i1 < 0) throw std::invalid_argument("points coincide: their convex hull has no volume");
  for (int i = 1; i < n && i2 < 0; ++i)
    if (!CGAL::collinear(pts[0], pts[i1], pts[i])) i2 = i;
  if (i2 < 0) throw std::invalid_argument("points are collinear: their convex hull has no volume");
  for (int i = 1; i < n && i3 < 0; ++i)
    if (CGAL::orientation(pts[0], pts[i1], pts[i2], pts[i]) != CGAL::COPLANAR) i3 = i;
  if (i3 < 0) throw std::invalid_argument("points are coplanar: their convex hull has no volume");
  if (CGAL::orientation(pts[0], pts[i1], pts[i2], pts[i3]) == CGAL::POSITIVE) std::swap(i1, i2);
  std::vector<Tri> tris = {{0, i1, i2}, {0, i3, i1}, {i1, i3, i2}, {i2, i3, 0}};

  for (int p = 1; p < n; ++p) {
    if (p == i1 || p == i2 || p == i3) continue;
    std::vector<char> seen(tris.size(), 0);
    bool any = false;
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (CGAL::orientation(pts[tris[t][0]], pts[tris[t][1]], pts[tris[t][2]], pts[p]) == CGAL::POSITIVE)
        seen[t] = 1, any = true;
    if (!any) continue;    // inside or on the hull
    const auto edges = edge_map(tris);
    std::vector<Tri> next;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (!seen[t]) {
        next.push_back(tris[t]);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][k], b = tris[t][(k + 1) % 3];
        if (!seen[edges.at({b, a})]) next.push_back({a, b, p});    // horizon edge
      }
    }
    tris.swap(next);
  }
  return tris;
}
}    // namespace

Polyhedron convex_hull(const std::vector<Vec3> &input)
{
  if (input.size() < 4) throw std::invalid_argument("convex hull needs at least 4 points");
  std::vector<Point> pts;
  pts.reserve(input.size());
  for (const Vec3 &v : input) pts.emplace_back(v.x(), v.y(), v.z());
  const std::vector<Tri> tris = hull_triangles(pts);
  const auto edges = edge_map(tris);

  // union of adjacent hull triangles that lie in one plane (exact coplanarity test)
  const int ntri = int(tris.size());
  std::vector<int> parent(ntri);
  std::iota(parent.begin(), parent.end(), 0);
  for (int t = 0; t < ntri; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      const int u = edges.at({b, a});
      if (u < t) continue;    // each shared edge once
      const int apex = tris[u][0] + tris[u][1] + tris[u][2] - a - b;
      if (CGAL::coplanar(pts[a], pts[b], pts[tris[t][(k + 2) % 3]], pts[apex])) {
        const int ra = find_root(parent, t), rb = find_root(parent, u);
        if (ra != rb) parent[ra] = rb;
      }
    }

  // each merged region's boundary: edges whose reverse lies in another region, chained
  // source -> target into one counter-clockwise loop
  std::map<int, std::map<int, int>> next_of;    // region -> (source vertex -> target vertex)
  for (const auto &kv : edges) {
    const int r = find_root(parent, kv.second);
    if (r == find_root(parent, edges.at({kv.first.second, kv.first.first}))) continue;
    next_of[r][kv.first.first] = kv.first.second;
  }
  std::vector<std::vector<int>> loops;
  for (auto &kv : next_of) {
    const auto &nxt = kv.second;
    std::vector<int> loop;
    const int start = nxt.begin()->first;
    int v = start;
    do {
      loop.push_back(v);
      v = nxt.at(v);
    } while (v != start && loop.size() <= nxt.size());
    loops.push_back(loop);
  }

  // a vertex collinear with its two loop neighbours is not a corner of the polytope
  // (and a vertex inside a merged face, possible for an input point on a face, is in no loop)
  std::vector<int> corner(input.size(), 0);
  for (const auto &loop : loops)
    for (int v : loop) corner[v] = 1;
  for (const auto &loop : loops) {
    const std::size_t m = loop.size();
    for (std::size_t k = 0; k < m; ++k)
      if (CGAL::collinear(pts[loop[(k + m - 1) % m]], pts[loop[k]], pts[loop[(k + 1) % m]])) corner[loop[k]] = 0;
  }

  // canonical output: vertices in input order, each face starting at its lowest vertex,
  // faces sorted (so every rank and every call builds the same description)
  Polyhedron out;
  std::vector<int> index(input.size(), -1);
  for (std::size_t i = 0; i < input.size(); ++i)
    if (corner[i]) {
      index[i] = int(out.vertices.size());
      out.vertices.push_back(input[i]);
    }
  for (const auto &loop : loops) {
    std::vector<int> face;
    for (int v : loop)
      if (index[v] >= 0) face.push_back(index[v]);
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    out.faces.push_back(face);
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

}    // namespace bcm
