/* BCM core: convex cell contacts by separating axes and face clipping. */
#include "core/polyhedron_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace bcm {
namespace {

constexpr double BIG = std::numeric_limits<double>::max();

// the work arrays are one per thread, reached through a call that is not inlined: GCC otherwise
// looks a thread_local up again (__tls_get_addr) at every use inside the loops
#if defined(__GNUC__)
#define BCM_SCRATCH __attribute__((noinline))
#else
#define BCM_SCRATCH
#endif

// separation of b from face f of a: min over b's vertices of the signed distance to f's plane;
// or, as soon as it is known to be below `floor`, a value below it (the callers only compare
// it with a floor: the largest so far, or the alert distance)
double face_separation(const ConvexBody &a, int f, const ConvexBody &b, double floor = -BIG)
{
  double s = BIG;
  const Vec3 &n = a.normal[f];
  const double offset = a.offset[f];
  for (const Vec3 &v : b.vertices) {
    s = std::min(s, n.dot(v));
    if (s - offset < floor) break;
  }
  return s - offset;
}

struct FaceQuery {
  double sep = -BIG;
  int face = -1;
  double others = -BIG;    // an upper bound of the separation along the other faces
};

// the face of a that separates b most (the lowest index of equals), or one that separates them
// by more than alert. Face `first`, if any, is tried first: the last step's best face, its
// separation less `gap` a floor that ends the other faces' loops after a vertex or two (what a
// loop ended so gives is an upper bound of that face's separation, below the floor). The result
// is the same as in index order, but which separating face is returned. `first_sep`, if given,
// is face first's separation, computed already.
FaceQuery best_face(const ConvexBody &a, const ConvexBody &b, double alert, int first, double gap = 0.0,
                    const double *first_sep = nullptr)
{
  FaceQuery q;
  const int nf = int(a.faces.size());
  if (first >= nf) first = -1;
  if (first >= 0) {
    q.sep = first_sep ? *first_sep : face_separation(a, first, b), q.face = first;
    if (q.sep > alert) return q;
  }
  for (int f = 0; f < nf; ++f) {
    if (f == first) continue;
    const double s = face_separation(a, f, b, q.sep - gap);
    if (s > q.sep || (s == q.sep && f < q.face)) {
      q.others = std::max(q.others, q.sep);
      q.sep = s, q.face = f;
    } else {
      q.others = std::max(q.others, s);
    }
    if (s > alert) break;    // a separating axis: no contact
  }
  return q;
}

// best_face, or, where the kept face's separation lies above the bound of the others (by a
// margin for rounding), that face alone: the same answer (doc/Howto_bcm.rst, "Contact
// detection"). `others` is the bound less the travel, `travel` that of b's vertices in a's frame;
// with a bound to keep, the others are searched to `gap` below the best and their bound kept.
FaceQuery kept_or_best_face(const ConvexBody &a, const ConvexBody &b, double alert, int first, double others,
                            double travel, double gap, bool &kept)
{
  kept = false;
  if (first >= 0 && first < int(a.faces.size()) && others < SeparationBound::NONE) {
    const double s = face_separation(a, first, b);
    if (s > others + travel + 1e-9 * (a.radius + b.radius)) {
      kept = true;
      FaceQuery q;
      q.sep = s, q.face = first;
      return q;
    }
    return best_face(a, b, alert, first, gap, &s);
  }
  return best_face(a, b, alert, first, gap);
}

struct EdgeQuery {
  double sep = -BIG;
  int ea = -1, eb = -1;
  Vec3 axis = Vec3::Zero();
};

// Gregorius' test: the Gauss-map arcs of edge i of a, (na1, na2), and of edge j of b,
// (nb1, nb2) = (-normal[fa], -normal[fb]), cross, i.e. the two edges form a face of the
// Minkowski difference, from cba = nb1 . arc_a, dba = nb2 . arc_a, adc = na1 . arc_b and
// bdc = na2 . arc_b (the negations of b's normals cancel in nb1 x nb2 = arc_b and flip the
// signs of cba and dba together). One branch on the three signs together: few pairs pass, so
// it is rarely taken and well predicted.
inline bool arcs_cross(double cba, double dba, double adc, double bdc)
{
  return (cba * dba < 0.0) & (adc * bdc < 0.0) & (cba * bdc > 0.0);
}

// the axis of an edge pair whose arcs cross (out of A) and the separation along it; false for
// parallel edges (a face axis covers them)
inline bool edge_axis(const ConvexBody &a, int i, const ConvexBody &b, int j, Vec3 &axis, double &sep)
{
  const auto &ea = a.edges[i], &eb = b.edges[j];
  axis = ea.dir.cross(eb.dir);
  const double len = axis.norm();
  if (len < 1e-12 * ea.dir.norm() * eb.dir.norm()) return false;
  axis /= len;
  if (axis.dot(a.normal[ea.fa] + a.normal[ea.fb]) < 0.0) axis = -axis;    // into the edge's normal cone: out of A
  sep = axis.dot(b.vertices[eb.a] - a.vertices[ea.a]);
  return true;
}

// edge i of a and edge j of b when their arcs cross: their axis and the separation along it
bool edge_pair(const ConvexBody &a, int i, const ConvexBody &b, int j, Vec3 &axis, double &sep)
{
  const auto &ea = a.edges[i], &eb = b.edges[j];
  const double cba = -b.normal[eb.fa].dot(ea.arc), dba = -b.normal[eb.fb].dot(ea.arc);
  const double adc = a.normal[ea.fa].dot(eb.arc), bdc = a.normal[ea.fb].dot(eb.arc);
  return arcs_cross(cba, dba, adc, bdc) && edge_axis(a, i, b, j, axis, sep);
}

// index of the lowest set bit of w != 0
inline int lowest_bit(std::uint64_t w)
{
#if defined(__GNUC__)
  return __builtin_ctzll(w);
#else
  int k = 0;
  while (!(w & 1)) w >>= 1, ++k;
  return k;
#endif
}

// the edge search's work arrays, reused from call to call
struct EdgeScratch {
  std::vector<char> keep_a, keep_b, used;
  std::vector<double> height;
  std::vector<int> faces_a, faces_b;
  std::vector<std::uint64_t> masks;
};

BCM_SCRATCH EdgeScratch &edge_scratch()
{
  thread_local EdgeScratch work;
  return work;
}

// Which edges of a can be in a pair that separates by more than `floor`. For a pair whose arcs
// cross, the axis u lies on the arc of a's edge i and b's edge is b's support along -u, so the
// separation is at most u . (c - x) - r for any x on the edge and the ball of radius r about b's
// center c inside b. Over the arc, u = s n1 + t n2 (the edge's two face normals) with s, t >= 0
// and 1 <= s + t <= 2 / |n1 + n2|, so u . (c - x) <= 2 h / |n1 + n2| with h = max(h1, h2), h_f
// the height of c over face f (h itself where h <= 0). No pair of a skipped edge passes `floor`
// (a margin covers rounding), so the search over the others returns what the full one does
// wherever it matters (doc/Howto_bcm.rst, "Contact detection"). False if all are skipped.
bool relevant_edges(const ConvexBody &a, const ConvexBody &b, double floor, std::vector<char> &keep,
                    std::vector<double> &height)
{
  const int ne = int(a.edges.size());
  keep.assign(std::size_t(ne), 1);
  if (b.inradius < 0.0) return ne > 0;
  const double limit = floor + b.inradius - 1e-9 * (a.radius + b.radius);
  height.resize(a.normal.size());
  for (std::size_t f = 0; f < a.normal.size(); ++f) height[f] = a.normal[f].dot(b.center) - a.offset[f];
  bool any = false;
  for (int i = 0; i < ne; ++i) {
    const auto &e = a.edges[i];
    const double h = std::max(height[e.fa], height[e.fb]);
    // the bound is h where h <= 0, and at least h where h > 0; for 0 < h <= limit, is
    // 2 h / |n1 + n2| > limit? squared, with |n1 + n2|^2 = 2 (1 + n1 . n2)
    if (h <= 0.0 || h > limit) keep[i] = h > limit;
    else keep[i] = 2.0 * h * h > limit * limit * (1.0 + a.normal[e.fa].dot(a.normal[e.fb]));
    any = any || keep[i];
  }
  return any;
}

// the edge pairs whose arcs cross: the only edge axes that can be the axis of least
// penetration. The Gauss-map test of a pair reads the signs of four products, each of a face
// normal of one cell with an arc of the other (the same numbers as edge_pair's, so the same
// pairs pass). Their signs are kept as bit masks over b's edges, NW words of 64: those of a's
// normals with b's arcs once per face of a that a kept edge runs along, those of b's normals
// with an arc of a once per kept edge of a, spread to b's edges through the masks of the edges
// that run along each face. A word of edges of b is then tested at once, and only the pairs of
// kept edges that pass are measured, in the order of the pair loop. NW is a constant so that an
// edge's masks stay in registers.
template <int NW> EdgeQuery best_edges_masked(const ConvexBody &a, const ConvexBody &b, double alert, EdgeScratch &work)
{
  using Word = std::uint64_t;
  EdgeQuery q;
  const int nb = int(b.edges.size()), nfa = int(a.normal.size()), nfb = int(b.normal.size());
  const std::vector<char> &keep_a = work.keep_a, &keep_b = work.keep_b;
  std::vector<int> &faces_a = work.faces_a, &faces_b = work.faces_b;
  std::vector<char> &used = work.used;
  // per face of a: the kept edges j of b with a.normal . b.arc_j > 0 (pos), < 0 (neg); per face
  // f of b: the kept edges of b whose first face is f, whose second is f
  work.masks.assign(std::size_t(2 * (nfa + nfb)) * NW, 0);
  Word *a_pos = work.masks.data(), *a_neg = a_pos + nfa * NW, *b_first = a_neg + nfa * NW, *b_second = b_first + nfb * NW;
  Word kept_b[NW] = {};
  used.assign(std::size_t(nfa + nfb), 0);
  faces_b.clear();
  for (int j = 0; j < nb; ++j) {
    if (!keep_b[j]) continue;
    const Word bit = Word(1) << (j % 64);
    const auto &e = b.edges[j];
    kept_b[j / 64] |= bit;
    b_first[e.fa * NW + j / 64] |= bit;
    b_second[e.fb * NW + j / 64] |= bit;
    for (int f : {e.fa, e.fb})
      if (!used[nfa + f]) used[nfa + f] = 1, faces_b.push_back(f);
  }
  faces_a.clear();
  for (int i = 0; i < int(a.edges.size()); ++i) {
    if (!keep_a[i]) continue;
    for (int g : {a.edges[i].fa, a.edges[i].fb})
      if (!used[g]) used[g] = 1, faces_a.push_back(g);
  }
  for (int g : faces_a) {
    const Vec3 n = a.normal[g];
    for (int w = 0; w < NW; ++w) {
      // word w's kept edges, k its bit: the masks built in registers
      Word pos = 0, neg = 0;
      for (Word m = kept_b[w]; m; m &= m - 1) {
        const int k = lowest_bit(m);
        const double d = n.dot(b.edges[64 * w + k].arc);
        pos |= Word(d > 0.0) << k;
        neg |= Word(d < 0.0) << k;
      }
      a_pos[g * NW + w] = pos, a_neg[g * NW + w] = neg;
    }
  }
  Vec3 axis;
  double s;
  for (int i = 0; i < int(a.edges.size()); ++i) {
    if (!keep_a[i]) continue;
    const auto &ea = a.edges[i];
    // the edges j of b with b's first (second) face's normal . a's arc < 0 (pos) or > 0 (neg),
    // i.e. cba (dba) > 0, < 0; the faces no kept edge of b runs along add nothing
    Word c_pos[NW] = {}, c_neg[NW] = {}, d_pos[NW] = {}, d_neg[NW] = {};
    for (int f : faces_b) {
      const double u = b.normal[f].dot(ea.arc);    // cba or dba = -u, for the edges along f
      const Word below = -Word(u < 0.0), above = -Word(u > 0.0);
      const Word *first = b_first + f * NW, *second = b_second + f * NW;
      for (int w = 0; w < NW; ++w) {
        c_pos[w] |= first[w] & below, c_neg[w] |= first[w] & above;
        d_pos[w] |= second[w] & below, d_neg[w] |= second[w] & above;
      }
    }
    const Word *adc_pos = a_pos + ea.fa * NW, *adc_neg = a_neg + ea.fa * NW;
    const Word *bdc_pos = a_pos + ea.fb * NW, *bdc_neg = a_neg + ea.fb * NW;
    for (int w = 0; w < NW; ++w) {
      // cba dba < 0, adc bdc < 0 and cba bdc > 0 (arcs_cross); c and d hold kept edges only
      Word pass = ((c_pos[w] & d_neg[w]) | (c_neg[w] & d_pos[w])) &
          ((adc_pos[w] & bdc_neg[w]) | (adc_neg[w] & bdc_pos[w])) & ((c_pos[w] & bdc_pos[w]) | (c_neg[w] & bdc_neg[w]));
      for (; pass; pass &= pass - 1) {
        const int j = 64 * w + lowest_bit(pass);
        if (!edge_axis(a, i, b, j, axis, s)) continue;
        if (s > q.sep) q.sep = s, q.ea = i, q.eb = j, q.axis = axis;
        if (s > alert) return q;
      }
    }
  }
  return q;
}

// the best crossing edge pair, or the first that separates by more than alert; pairs that
// cannot separate by more than floor <= alert may be left out, and then q.sep <= floor
EdgeQuery best_edges(const ConvexBody &a, const ConvexBody &b, double alert, double floor)
{
  EdgeQuery q;
  EdgeScratch &work = edge_scratch();
  if (!relevant_edges(a, b, floor, work.keep_a, work.height) || !relevant_edges(b, a, floor, work.keep_b, work.height))
    return q;
  const std::vector<char> &keep_a = work.keep_a, &keep_b = work.keep_b;
  const std::size_t nb = b.edges.size();
  if (nb <= 64) return best_edges_masked<1>(a, b, alert, work);
  if (nb <= 128) return best_edges_masked<2>(a, b, alert, work);
  if (nb <= 256) return best_edges_masked<4>(a, b, alert, work);
  // a cell of more than 256 edges: pair by pair, the same test
  Vec3 axis;
  double s;
  for (int i = 0; i < int(a.edges.size()); ++i)
    for (int j = 0; j < int(nb); ++j) {
      if (!keep_a[i] || !keep_b[j] || !edge_pair(a, i, b, j, axis, s)) continue;
      if (s > q.sep) q.sep = s, q.ea = i, q.eb = j, q.axis = axis;
      if (s > alert) return q;
    }
  return q;
}

// closest points of two segments p1 + s d1 and p2 + t d2, s, t in [0, 1]
void closest_points(const Vec3 &p1, const Vec3 &d1, const Vec3 &p2, const Vec3 &d2, Vec3 &c1, Vec3 &c2)
{
  const Vec3 r = p1 - p2;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r), c = d1.dot(r), bb = d1.dot(d2);
  const double den = a * e - bb * bb;
  double s = den > 1e-300 ? std::clamp((bb * f - c * e) / den, 0.0, 1.0) : 0.0;
  double t = (bb * s + f) / e;
  if (t < 0.0) t = 0.0, s = std::clamp(-c / a, 0.0, 1.0);
  else if (t > 1.0) t = 1.0, s = std::clamp((bb - c) / a, 0.0, 1.0);
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

// clip polygon `poly` by the half-space m . x <= c (Sutherland-Hodgman)
void clip(std::vector<Vec3> &poly, const Vec3 &m, double c, std::vector<Vec3> &tmp)
{
  tmp.clear();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 &p = poly[k], &q = poly[(k + 1) % n];
    const double dp = m.dot(p) - c, dq = m.dot(q) - c;
    if (dp <= 0.0) tmp.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) tmp.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  poly.swap(tmp);
}

// the clipping's work arrays
struct ClipScratch {
  std::vector<Vec3> poly, tmp;
  std::vector<ContactPoint> points;
};

BCM_SCRATCH ClipScratch &clip_scratch()
{
  thread_local ClipScratch work;
  return work;
}

// the incident face of inc (the most opposed to the reference face rf of ref) clipped to the
// prism over the reference face: its points lie on inc and project into the reference face
void clip_incident_face(const ConvexBody &ref, int rf, const ConvexBody &inc, std::vector<Vec3> &poly,
                        std::vector<Vec3> &tmp)
{
  const Vec3 &nr = ref.normal[rf];
  int incf = 0;
  double most = BIG;
  for (int f = 0; f < int(inc.faces.size()); ++f) {
    const double d = inc.normal[f].dot(nr);
    if (d < most) most = d, incf = f;
  }
  poly.clear();
  for (int v : inc.faces[incf]) poly.push_back(inc.vertices[v]);
  const auto &rv = ref.faces[rf];
  for (std::size_t k = 0; k < rv.size() && !poly.empty(); ++k) {
    const Vec3 &p = ref.vertices[rv[k]], &q = ref.vertices[rv[(k + 1) % rv.size()]];
    const Vec3 side = (q - p).cross(nr);
    clip(poly, side, side.dot(p), tmp);
  }
}

// Whether no axis u can separate the cells by more than `floor`, as the clipped incident face
// shows (doc/Howto_bcm.rst, "Contact detection"). For y in one cell and x in the other, the
// separation along u is at most u . (y - x) <= |y - x|; for a point y of one cell inside the
// other at depth d, at most -d; for a point inside both, at depths d1 and d2, at most -(d1 + d2).
// The points of the clipped face lie on the incident cell and project into the reference face:
// each with its projection is a pair; the deepest is a point of one cell in the other; halfway
// between their centroid and its projection, where the faces have sunk into each other, lies a
// point that can be inside both. False when none of them shows it.
bool no_axis_above(const ConvexBody &ref, int rf, const ConvexBody &inc, const std::vector<Vec3> &poly, double floor)
{
  if (poly.empty()) return false;
  const Vec3 &nr = ref.normal[rf];
  double nearest = BIG, deepest = BIG;
  const Vec3 *sunk = nullptr;
  Vec3 c = Vec3::Zero();
  for (const Vec3 &p : poly) {
    const double g = nr.dot(p) - ref.offset[rf];
    nearest = std::min(nearest, std::fabs(g));
    if (g < deepest) deepest = g, sunk = &p;
    c += p;
  }
  if (nearest <= floor) return true;
  if (deepest >= 0.0) return false;
  // (a depth counts inside a cell only: the distance outside can exceed the planes' distance)
  const double inside = std::min(0.0, floor);
  if (depth_in(ref, *sunk, inside) <= inside) return true;
  c /= double(poly.size());
  const double g = nr.dot(c) - ref.offset[rf];
  if (g >= 0.0) return false;
  const Vec3 mid = c - 0.5 * g * nr;
  const double dr = depth_in(ref, mid, 0.0);
  if (dr > 0.0) return false;
  const double stop = std::min(0.0, floor - dr);
  return depth_in(inc, mid, stop) <= stop;
}

// An upper bound of the separation of two cells along every axis, given the largest over their
// face axes and crossing edge pairs, `axes` (doc/Howto_bcm.rst, "Contact detection"). Where
// that is negative the cells interpenetrate, and it is the separation itself: the face normals
// of their Minkowski difference are those axes. Otherwise a point of the clipped incident face
// and its projection into the reference face are a pair of points, one in each cell, and the
// separation is at most their distance.
double separation_bound(const ConvexBody &ref, int rf, const std::vector<Vec3> &poly, double axes, double size)
{
  if (axes <= -1e-9 * size) return axes;
  double nearest = BIG;
  for (const Vec3 &p : poly) nearest = std::min(nearest, std::fabs(ref.normal[rf].dot(p) - ref.offset[rf]));
  return poly.empty() ? std::numeric_limits<double>::infinity() : nearest;
}

}    // namespace

int reduce_to_four(ContactPoint *p, int n, const Vec3 &normal)
{
  if (n <= 4) return n;
  int keep[4];
  keep[0] = 0;    // deepest
  for (int i = 1; i < n; ++i)
    if (p[i].gap < p[keep[0]].gap) keep[0] = i;
  double best = -1.0;
  keep[1] = -1;    // farthest from it
  for (int i = 0; i < n; ++i) {
    const double d = (p[i].x - p[keep[0]].x).squaredNorm();
    if (i != keep[0] && d > best) best = d, keep[1] = i;
  }
  best = -1.0;
  keep[2] = -1;    // largest triangle
  for (int i = 0; i < n; ++i) {
    if (i == keep[0] || i == keep[1]) continue;
    const double a = std::fabs((p[keep[1]].x - p[keep[0]].x).cross(p[i].x - p[keep[0]].x).dot(normal));
    if (a > best) best = a, keep[2] = i;
  }
  best = -1.0;
  keep[3] = -1;    // largest added area
  for (int i = 0; i < n; ++i) {
    if (i == keep[0] || i == keep[1] || i == keep[2]) continue;
    double a = 0.0;
    for (int k = 0; k < 3; ++k)
      a += std::fabs((p[keep[k]].x - p[i].x).cross(p[keep[(k + 1) % 3]].x - p[i].x).dot(normal));
    if (a > best) best = a, keep[3] = i;
  }
  ContactPoint out[4];
  for (int k = 0; k < 4; ++k) out[k] = p[keep[k]];
  for (int k = 0; k < 4; ++k) p[k] = out[k];
  return 4;
}

bool still_separated(const ConvexBody &a, const ConvexBody &b, const SeparatingFeature &f, double alert)
{
  Vec3 axis;
  double s;
  switch (f.kind) {
    case SeparatingFeature::FACE_A: return face_separation(a, f.i, b, alert) > alert;
    case SeparatingFeature::FACE_B: return face_separation(b, f.i, a, alert) > alert;
    case SeparatingFeature::EDGES: return edge_pair(a, f.i, b, f.j, axis, s) && s > alert;
    default: return false;
  }
}

bool collide(const ConvexBody &a, const ConvexBody &b, double alert, ContactManifold &m, SeparatingFeature *separating,
             SeparationBound *bound)
{
  m.npoints = 0;
  SeparatingFeature unused;
  SeparatingFeature &feature = separating ? *separating : unused;
  feature.kind = SeparatingFeature::NONE, feature.i = feature.j = -1;
  if (bound) bound->edges_used = false, bound->faces_used = 0;
  if ((b.center - a.center).norm() > a.radius + b.radius + alert) return false;
  const double size = a.radius + b.radius;
  // with a bound kept, the other faces are searched to a hundredth of the cells' size below the
  // best, so that the bound holds over the next tests
  const double gap = bound ? 1e-2 * size : 0.0;
  const double others_a = bound ? bound->other_faces_a : SeparationBound::NONE;
  const double others_b = bound ? bound->other_faces_b : SeparationBound::NONE;
  bool kept_a = false, kept_b = false;
  const FaceQuery fa = kept_or_best_face(a, b, alert, feature.face_a, others_a, bound ? bound->travel : 0.0, gap, kept_a);
  if (fa.sep > alert) {
    feature.kind = SeparatingFeature::FACE_A, feature.i = fa.face;
    return false;
  }
  const FaceQuery fb = kept_or_best_face(b, a, alert, feature.face_b, others_b, bound ? bound->travel_of_a : 0.0, gap, kept_b);
  if (fb.sep > alert) {
    feature.kind = SeparatingFeature::FACE_B, feature.i = fb.face;
    return false;
  }
  // (a cell of more faces than a hint can hold is searched in order)
  feature.face_a = std::int16_t(fa.face <= INT16_MAX ? fa.face : -1);
  feature.face_b = std::int16_t(fb.face <= INT16_MAX ? fb.face : -1);
  if (bound) {
    bound->faces_used = int(kept_a) + int(kept_b);
    if (!kept_a) bound->other_faces_a = feature.face_a >= 0 ? fa.others - bound->travel : SeparationBound::NONE;
    if (!kept_b) bound->other_faces_b = feature.face_b >= 0 ? fb.others - bound->travel_of_a : SeparationBound::NONE;
  }
  const double sface = std::max(fa.sep, fb.sep);
  // a face axis unless an edge pair separates clearly more: face contacts give stable manifolds
  const double edge_floor = sface + 1e-4 * size + 0.05 * std::fabs(sface);
  const double floor = std::min(alert, edge_floor);

  // reference face: A's unless B's separates clearly more (a bias keeps the choice stable)
  const bool ref_a = fa.sep >= fb.sep - 1e-4 * size;
  const ConvexBody &ref = ref_a ? a : b, &inc = ref_a ? b : a;
  const int rf = ref_a ? fa.face : fb.face;
  const Vec3 nr = ref.normal[rf];
  ClipScratch &work = clip_scratch();
  std::vector<Vec3> &poly = work.poly;
  clip_incident_face(ref, rf, inc, poly, work.tmp);

  // the edge pairs, unless the separation bound carried over from an earlier call or the clipped
  // face shows that none can pass the floor (a margin covers rounding); cells of unknown
  // inradius, the tests' reference, are searched in full
  const bool shortcut = a.inradius >= 0.0 && b.inradius >= 0.0;
  const double below = floor - 1e-9 * size;
  if (bound) bound->edges_used = bound->less_travel + bound->travel <= below;
  if (!(bound && bound->edges_used) && (!shortcut || !no_axis_above(ref, rf, inc, poly, below))) {
    // (to bound the separation below, only the pairs that cannot pass the faces' are left out)
    const EdgeQuery ee = best_edges(a, b, alert, bound ? sface : floor);
    if (ee.sep > alert) {
      feature.kind = SeparatingFeature::EDGES, feature.i = ee.ea, feature.j = ee.eb;
      return false;
    }
    if (ee.ea >= 0 && ee.sep > edge_floor) {
      const auto &ea = a.edges[ee.ea], &eb = b.edges[ee.eb];
      Vec3 ca, cb;
      closest_points(a.vertices[ea.a], a.vertices[ea.b] - a.vertices[ea.a], b.vertices[eb.a],
                     b.vertices[eb.b] - b.vertices[eb.a], ca, cb);
      m.normal = ee.axis;
      m.kind = ContactManifold::EDGE_EDGE;
      m.points[0] = {0.5 * (ca + cb), ee.sep};
      m.npoints = 1;
      return true;
    }
    if (bound) bound->less_travel = separation_bound(ref, rf, poly, std::max(sface, ee.sep), size) - bound->travel;
  }

  std::vector<ContactPoint> &pts = work.points;
  pts.clear();
  for (const Vec3 &p : poly) {
    const double g = nr.dot(p) - ref.offset[rf];
    if (g <= alert) pts.push_back({p - 0.5 * g * nr, g});
  }
  // the clipped face can miss the contact: a vertex at the rim of the reference face, about to
  // hit the other cell or already in it. The point then goes to the vertex of either cell
  // deepest in the other (least of its face distances), not to the incident vertex deepest
  // along the normal: that one may lie beside the face, away from the contact, and a point
  // there lets the true one sink. It enters with the face's separation, a lower bound of its
  // true gap: conservative.
  const double sref = ref_a ? fa.sep : fb.sep;
  double gmin = BIG;
  for (const auto &p : pts) gmin = std::min(gmin, p.gap);
  if (gmin > sref + 1e-9 * size && sref <= alert) {
    Vec3 x = Vec3::Zero();
    double least = BIG;
    // (a vertex is left as soon as its depth is known not to be the least)
    for (const Vec3 &v : inc.vertices) {
      const double d = depth_in(ref, v, least);
      if (d < least) least = d, x = v - 0.5 * sref * nr;
    }
    for (const Vec3 &v : ref.vertices) {
      const double d = depth_in(inc, v, least);
      if (d < least) least = d, x = v + 0.5 * sref * nr;
    }
    pts.push_back({x, sref});
  }
  if (pts.empty()) return false;
  m.normal = ref_a ? nr : Vec3(-nr);
  m.kind = ref_a ? ContactManifold::FACE_A : ContactManifold::FACE_B;
  m.npoints = reduce_to_four(pts.data(), int(pts.size()), nr);
  for (int k = 0; k < m.npoints; ++k) m.points[k] = pts[k];
  return true;
}

bool plane_contact(const Vec3 &normal, double offset, const ConvexBody &b, double alert, ContactManifold &m)
{
  m.npoints = 0;
  if (normal.dot(b.center) - offset > b.radius + alert) return false;
  std::vector<ContactPoint> &pts = clip_scratch().points;
  pts.clear();
  for (const Vec3 &v : b.vertices) {
    const double g = normal.dot(v) - offset;
    if (g <= alert) pts.push_back({v - 0.5 * g * normal, g});
  }
  if (pts.empty()) return false;
  m.normal = normal;
  m.kind = ContactManifold::PLANE;
  std::sort(pts.begin(), pts.end(), [](const ContactPoint &x, const ContactPoint &y) { return x.gap < y.gap; });
  m.npoints = std::min(int(pts.size()), int(ContactManifold::MAXPOINTS));
  for (int k = 0; k < m.npoints; ++k) m.points[k] = pts[k];
  return true;
}

}    // namespace bcm
