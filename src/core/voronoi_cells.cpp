/* BCM core: Voronoi cells of seeds inside a convex grain, by half-space clipping with named
   vertices (doc/Howto_bcm.rst, "Grains and cells"). */
#include "core/voronoi_cells.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

namespace bcm {
namespace {

using Real = long double;    // vertex construction and side tests, rounded once to double
using Vec3r = Eigen::Matrix<Real, 3, 1>;

// The sites a vertex is equidistant from or lies on, sorted. Seeds are sites 0..n-1, grain
// faces n..n+F-1. Every vertex of cell i has site i; a vertex made by clipping has exactly 4.
constexpr int MAXSITES = 32;
struct Sites {
  int n = 0;
  std::array<int, MAXSITES> s{};
};

Sites common_sites(const Sites &a, const Sites &b)
{
  Sites c;
  int i = 0, j = 0;
  while (i < a.n && j < b.n) {
    if (a.s[i] < b.s[j]) ++i;
    else if (b.s[j] < a.s[i]) ++j;
    else c.s[c.n++] = a.s[i++], ++j;
  }
  return c;
}

struct LocalVertex {
  int id;    // index into the tessellation's vertex table
  Sites sites;
};
struct LocalFace {
  int site;    // the seed across the face, or n + grain face
  std::vector<int> v;
};
struct WorkCell {
  std::vector<LocalVertex> verts;
  std::vector<LocalFace> faces;
};

struct Plane {
  Vec3r n;
  Real c;    // inside: n.x <= c
};

class Cutter {
 public:
  Cutter(const Polyhedron &grain, const std::vector<Vec3> &seeds, double degenerate) :
      grain_(grain), seeds_(seeds), n_(int(seeds.size())), nf_(int(grain.faces.size()))
  {
    for (int f = 0; f < nf_; ++f) {
      const Vec3 a = face_area_vector(grain, f);
      Plane p;
      p.n = a.normalized().cast<Real>();
      p.c = p.n.dot(face_center(grain, f).cast<Real>());
      face_planes_.push_back(p);
    }
    // grain vertices keep their own coordinates: they are vertices 0..nv-1 of the table
    vertices_ = grain.vertices;
    incident_.assign(grain.vertices.size(), {});
    for (int f = 0; f < nf_; ++f)
      for (int v : grain.faces[f]) {
        Sites &s = incident_[v];
        if (s.n < MAXSITES - 1) s.s[s.n] = n_ + f;
        ++s.n;    // counted on, so that run() can refuse a vertex on too many faces
      }
    for (auto &s : incident_) std::sort(s.s.begin(), s.s.begin() + std::min(s.n, MAXSITES - 1));
    // mean seed spacing: the length that the degeneracy threshold is relative to
    Vec3 lo = grain.vertices[0], hi = lo;
    for (const Vec3 &v : grain.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    spacing_ = std::cbrt((hi - lo).prod() / std::max(1, n_));
    threshold_ = degenerate * spacing_;
  }

  Tessellation run()
  {
    Tessellation t;
    if (n_ + nf_ >= 65536) return fail("more than 65535 seeds and grain faces");
    for (std::size_t v = 0; v < incident_.size(); ++v)
      if (incident_[v].n < 3 || incident_[v].n >= MAXSITES - 1)
        return fail("a grain vertex on fewer than 3 or more than 30 faces");
    for (int i = 0; i < n_; ++i) {
      WorkCell cell = start_cell(i);
      // nearest seeds first: they cut most, so the later clips find nothing to cut
      std::vector<int> order;
      for (int j = 0; j < n_; ++j)
        if (j != i) order.push_back(j);
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        const double da = (seeds_[a] - seeds_[i]).squaredNorm(), db = (seeds_[b] - seeds_[i]).squaredNorm();
        return da < db || (da == db && a < b);
      });
      double reach = cell_reach(cell, i);
      for (int j : order) {
        // a cell within half the seed distance of its seed is not cut by that bisector
        if (reach < 0.5 * (seeds_[j] - seeds_[i]).norm() - 2.0 * threshold_) continue;
        const std::string bad = clip(cell, i, j);
        reach = cell_reach(cell, i);
        if (!bad.empty()) return fail(bad);
      }
      t.cells.push_back(to_cell(cell));
    }
    for (auto &c : t.cells)
      for (auto &f : c.shape.faces)
        if (f.size() < 3) return fail("a cell face with fewer than 3 vertices");
    const std::string bad = check_shared(t);
    if (!bad.empty()) return fail(bad);
    return t;
  }

 private:
  const Polyhedron &grain_;
  const std::vector<Vec3> &seeds_;
  int n_, nf_;
  std::vector<Plane> face_planes_;
  std::vector<Sites> incident_;
  std::vector<Vec3> vertices_;
  std::unordered_map<std::uint64_t, int> named_;
  double spacing_, threshold_;

  static Tessellation fail(const std::string &why)
  {
    Tessellation t;
    t.error = why;
    return t;
  }

  // bisector of seeds a < b: points closer to a satisfy n.x <= c
  Plane bisector(int a, int b) const
  {
    const Vec3r sa = seeds_[a].cast<Real>(), sb = seeds_[b].cast<Real>();
    return {sb - sa, (sb.squaredNorm() - sa.squaredNorm()) / 2};
  }

  // the plane through a vertex of name {s0 < s1 < s2 < s3} for its site k (s0 is a seed)
  Plane plane_of(int s0, int sk) const { return sk < n_ ? bisector(s0, sk) : face_planes_[sk - n_]; }

  // how far the cell reaches from its seed
  double cell_reach(const WorkCell &cell, int i) const
  {
    double r2 = 0.0;
    for (const auto &v : cell.verts) r2 = std::max(r2, (vertices_[v.id] - seeds_[i]).squaredNorm());
    return std::sqrt(r2);
  }

  WorkCell start_cell(int i) const
  {
    WorkCell c;
    for (std::size_t v = 0; v < grain_.vertices.size(); ++v) {
      LocalVertex lv{int(v), {}};
      lv.sites.s[lv.sites.n++] = i;
      for (int k = 0; k < incident_[v].n; ++k) lv.sites.s[lv.sites.n++] = incident_[v].s[k];
      c.verts.push_back(lv);
    }
    for (int f = 0; f < nf_; ++f) c.faces.push_back({n_ + f, grain_.faces[f]});
    return c;
  }

  // the tessellation vertex named by 4 sites: made once, from 3 planes, in long double
  int named_vertex(const Sites &s, std::string &bad)
  {
    std::uint64_t key = 0;
    for (int k = 0; k < 4; ++k) key = (key << 16) | std::uint64_t(s.s[k]);
    const auto it = named_.find(key);
    if (it != named_.end()) return it->second;
    Eigen::Matrix<Real, 3, 3> a;
    Vec3r b;
    for (int k = 0; k < 3; ++k) {
      const Plane p = plane_of(s.s[0], s.s[k + 1]);
      a.row(k) = p.n.transpose();
      b[k] = p.c;
    }
    const Real det = a.determinant();
    const Real scale = a.row(0).norm() * a.row(1).norm() * a.row(2).norm();
    if (!(std::fabs(det) > 1.0e-12L * scale)) {
      bad = "three nearly parallel planes at a cell vertex";
      return -1;
    }
    const Vec3r x = a.partialPivLu().solve(b);
    vertices_.push_back(x.cast<double>());
    named_.emplace(key, int(vertices_.size()) - 1);
    return int(vertices_.size()) - 1;
  }

  // cut cell i by the bisector with seed j; the cap face is the face shared with cell j
  std::string clip(WorkCell &cell, int i, int j)
  {
    const int lo = std::min(i, j), hi = std::max(i, j);
    const Plane p = bisector(lo, hi);
    const Real pn = p.n.norm();
    const int nv = int(cell.verts.size());
    std::vector<char> out(nv);
    int nout = 0;
    for (int v = 0; v < nv; ++v) {
      // one signed distance for both cells of the pair: both take the same decision
      const Real d = p.n.dot(vertices_[cell.verts[v].id].cast<Real>()) - p.c;
      if (std::fabs(d) < threshold_ * pn) return "a cell vertex (nearly) on a bisector plane: degenerate seeds";
      out[v] = (i == lo) ? (d > 0) : (d < 0);
      nout += out[v];
    }
    if (nout == 0) return "";
    if (nout == nv) return "a seed whose cell is empty (seed outside the grain?)";

    std::vector<std::array<int, 3>> cut;    // edge (a, b) with a < b -> new local vertex
    std::string bad;
    auto crossing = [&](int a, int b) {
      const int ea = std::min(a, b), eb = std::max(a, b);
      for (const auto &e : cut)
        if (e[0] == ea && e[1] == eb) return e[2];
      Sites s = common_sites(cell.verts[a].sites, cell.verts[b].sites);
      if (s.n != 3) {
        bad = "a cell edge that is not on exactly two planes: degenerate seeds";
        return -1;
      }
      s.s[s.n++] = j;
      std::sort(s.s.begin(), s.s.begin() + 4);
      const int id = named_vertex(s, bad);
      if (id < 0) return -1;
      cell.verts.push_back({id, s});
      cut.push_back({ea, eb, int(cell.verts.size()) - 1});
      return int(cell.verts.size()) - 1;
    };

    std::vector<LocalFace> faces;
    std::vector<std::pair<int, int>> cap_edges;    // cap runs from where a face re-enters to where it left
    faces.reserve(cell.faces.size() + 1);
    for (LocalFace &f : cell.faces) {
      const int m = int(f.v.size());
      int fout = 0;
      for (int v : f.v) fout += out[v];
      if (fout == m) continue;
      if (fout == 0) {
        faces.push_back(std::move(f));
        continue;
      }
      LocalFace g{f.site, {}};
      int leave = -1, enter = -1, ncross = 0;
      for (int k = 0; k < m; ++k) {
        const int a = f.v[k], b = f.v[(k + 1) % m];
        if (!out[a]) g.v.push_back(a);
        if (out[a] != out[b]) {
          const int x = crossing(a, b);
          if (x < 0) return bad;
          g.v.push_back(x);
          (out[a] ? enter : leave) = x;
          ++ncross;
        }
      }
      if (ncross != 2) return "a face cut more than once: degenerate seeds";
      cap_edges.emplace_back(enter, leave);
      faces.push_back(std::move(g));
    }
    LocalFace cap{j, {}};
    int x = cap_edges.front().first;
    for (std::size_t k = 0; k < cap_edges.size(); ++k) {
      cap.v.push_back(x);
      auto next = std::find_if(cap_edges.begin(), cap_edges.end(), [&](const auto &e) { return e.first == x; });
      if (next == cap_edges.end()) return "an open cap polygon: degenerate seeds";
      x = next->second;
    }
    if (x != cap.v.front()) return "a cap polygon that does not close: degenerate seeds";
    faces.push_back(std::move(cap));

    // drop the vertices cut away
    std::vector<int> remap(cell.verts.size(), -1);
    std::vector<LocalVertex> kept;
    for (std::size_t v = 0; v < cell.verts.size(); ++v)
      if (v >= std::size_t(nv) || !out[v]) remap[v] = int(kept.size()), kept.push_back(cell.verts[v]);
    for (auto &f : faces)
      for (int &v : f.v) v = remap[v];
    cell.verts = std::move(kept);
    cell.faces = std::move(faces);
    return "";
  }

  VoronoiCell to_cell(const WorkCell &w) const
  {
    VoronoiCell c;
    for (const auto &v : w.verts) {
      c.shape.vertices.push_back(vertices_[v.id]);
      c.vertex_id.push_back(v.id);
    }
    for (const auto &f : w.faces) {
      c.shape.faces.push_back(f.v);
      c.neighbor.push_back(f.site < n_ ? f.site : -1);
    }
    return c;
  }

  // both sides of a shared face list the same vertices, in opposite cyclic order
  std::string check_shared(const Tessellation &t) const
  {
    for (int a = 0; a < n_; ++a)
      for (std::size_t fa = 0; fa < t.cells[a].neighbor.size(); ++fa) {
        const int b = t.cells[a].neighbor[fa];
        if (b < 0) continue;
        const auto &nb = t.cells[b].neighbor;
        const auto it = std::find(nb.begin(), nb.end(), a);
        if (it == nb.end()) return "a face whose neighbour cell has no face back: degenerate seeds";
        std::vector<int> ia, ib;
        for (int v : t.cells[a].shape.faces[fa]) ia.push_back(t.cells[a].vertex_id[v]);
        for (int v : t.cells[b].shape.faces[it - nb.begin()]) ib.push_back(t.cells[b].vertex_id[v]);
        if (ia.size() != ib.size()) return "the two sides of a shared face differ: degenerate seeds";
        std::reverse(ib.begin(), ib.end());
        const auto start = std::find(ib.begin(), ib.end(), ia[0]);
        if (start == ib.end()) return "the two sides of a shared face differ: degenerate seeds";
        std::rotate(ib.begin(), start, ib.end());
        if (ia != ib) return "the two sides of a shared face differ: degenerate seeds";
      }
    return "";
  }
};

}    // namespace

Tessellation voronoi_cells(const Polyhedron &grain, const std::vector<Vec3> &seeds, double degenerate)
{
  if (seeds.empty()) {
    Tessellation t;
    t.error = "no seeds";
    return t;
  }
  return Cutter(grain, seeds, degenerate).run();
}

std::vector<SharedFace> shared_faces(const Tessellation &t)
{
  std::vector<SharedFace> out;
  for (int a = 0; a < int(t.cells.size()); ++a)
    for (int fa = 0; fa < int(t.cells[a].neighbor.size()); ++fa) {
      const int b = t.cells[a].neighbor[fa];
      if (b <= a) continue;
      const auto &nb = t.cells[b].neighbor;
      const int fb = int(std::find(nb.begin(), nb.end(), a) - nb.begin());
      out.push_back({a, fa, b, fb});
    }
  return out;
}

}    // namespace bcm
