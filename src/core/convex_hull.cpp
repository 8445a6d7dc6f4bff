#include "core/convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <stdexcept>

namespace bcm {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

int find_root(std::vector<int> &parent, int i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}    // namespace

Polyhedron convex_hull(const std::vector<Vec3> &input)
{
  std::vector<Point> pts;
  pts.reserve(input.size());
  for (const Vec3 &v : input) pts.emplace_back(v.x(), v.y(), v.z());
  if (pts.size() < 4) throw std::invalid_argument("convex hull needs at least 4 points");

  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  if (CGAL::is_empty(mesh) || mesh.number_of_faces() < 4)
    throw std::invalid_argument("points are coplanar: their convex hull has no volume");

  // union of adjacent hull triangles that lie in one plane (exact coplanarity test)
  const int ntri = int(mesh.number_of_faces());
  std::vector<int> parent(ntri);
  std::iota(parent.begin(), parent.end(), 0);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const auto o = mesh.opposite(h);
    const Point &a = mesh.point(mesh.source(h));
    const Point &b = mesh.point(mesh.target(h));
    const Point &c = mesh.point(mesh.target(mesh.next(h)));
    const Point &d = mesh.point(mesh.target(mesh.next(o)));
    if (CGAL::coplanar(a, b, c, d)) {
      const int fa = find_root(parent, int(mesh.face(h).idx()));
      const int fb = find_root(parent, int(mesh.face(o).idx()));
      if (fa != fb) parent[fa] = fb;
    }
  }

  // each merged region's boundary: halfedges whose opposite lies in another region,
  // chained source -> target into one counter-clockwise loop
  std::map<int, std::map<int, int>> next_of;    // region -> (source vertex -> target vertex)
  for (auto h : mesh.halfedges()) {
    if (mesh.is_border(h)) continue;
    const int r = find_root(parent, int(mesh.face(h).idx()));
    const int ro = find_root(parent, int(mesh.face(mesh.opposite(h)).idx()));
    if (r == ro) continue;
    next_of[r][int(mesh.source(h).idx())] = int(mesh.target(h).idx());
  }

  std::vector<std::vector<int>> loops;
  for (auto &kv : next_of) {
    auto &nxt = kv.second;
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
  std::vector<int> corner(mesh.number_of_vertices(), 1);
  for (const auto &loop : loops) {
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Point &a = mesh.point(Mesh::Vertex_index(loop[(k + n - 1) % n]));
      const Point &b = mesh.point(Mesh::Vertex_index(loop[k]));
      const Point &c = mesh.point(Mesh::Vertex_index(loop[(k + 1) % n]));
      if (CGAL::collinear(a, b, c)) corner[loop[k]] = 0;
    }
  }

  // canonical output, independent of CGAL's internal order (which may use a random state):
  // vertices in the order of the input points, each face starting at its lowest vertex,
  // faces sorted
  std::map<std::array<double, 3>, int> input_index;
  for (int i = int(input.size()) - 1; i >= 0; --i) input_index[{input[i].x(), input[i].y(), input[i].z()}] = i;
  std::vector<std::pair<int, int>> order;    // (input index, mesh vertex)
  for (auto v : mesh.vertices()) {
    if (!corner[v.idx()]) continue;
    const Point &p = mesh.point(v);
    order.emplace_back(input_index.at({p.x(), p.y(), p.z()}), int(v.idx()));
  }
  std::sort(order.begin(), order.end());

  Polyhedron out;
  std::vector<int> index(mesh.number_of_vertices(), -1);
  for (const auto &o : order) {
    index[o.second] = int(out.vertices.size());
    out.vertices.push_back(input[o.first]);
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
