// Contact detection between convex cells: face-face, vertex-face and edge-edge configurations
// with known answers, and planes.
#include "core/convex_body.h"
#include "core/convex_hull.h"
#include "core/mass_properties.h"
#include "core/polyhedron_contact.h"
#include "core/primitives.h"
#include "core/random.h"

#include <gtest/gtest.h>

using namespace bcm;

namespace {
ConvexBody place(const Polyhedron &p, const Quat &q, const Vec3 &x)
{
  return convex_body(transformed(p, q, x), x);
}
}    // namespace

TEST(PolyhedronContact, CubeOnLargerCubeGivesFourPointsWithTheGap)
{
  const ConvexBody a = place(make_box(2, 2, 2), Quat::Identity(), Vec3(0, 0, 0));
  const ConvexBody b = place(make_box(1, 1, 1), Quat::Identity(), Vec3(0.2, -0.1, 1.5 + 0.01));
  ContactManifold m;
  ASSERT_TRUE(collide(a, b, 0.05, m));
  EXPECT_EQ(m.npoints, 4);
  EXPECT_NEAR((m.normal - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  for (int k = 0; k < m.npoints; ++k) {
    EXPECT_NEAR(m.points[k].gap, 0.01, 1e-14);
    EXPECT_NEAR(m.points[k].x.z(), 1.005, 1e-14);
    EXPECT_NEAR(std::fabs(m.points[k].x.x() - 0.2), 0.5, 1e-14);
  }
  // out of the alert distance: nothing
  EXPECT_FALSE(collide(a, b, 0.005, m));
  // the other way round: normal reversed
  ASSERT_TRUE(collide(b, a, 0.05, m));
  EXPECT_NEAR((m.normal + Vec3::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(PolyhedronContact, TiltedFaceGivesPointsWithTheirOwnGaps)
{
  // unit cube rotated by a small angle about y, resting on one edge over a large cube
  const double ang = 0.02;
  const Quat q(Eigen::AngleAxisd(ang, Vec3::UnitY()));
  const ConvexBody a = place(make_box(4, 4, 2), Quat::Identity(), Vec3(0, 0, 0));
  const double h = 0.5 * (std::cos(ang) + std::sin(ang));    // lowest vertex at z = 1
  const ConvexBody b = place(make_box(1, 1, 1), q, Vec3(0, 0, 1.0 + h));
  ContactManifold m;
  ASSERT_TRUE(collide(a, b, 0.1, m));
  EXPECT_EQ(m.npoints, 4);
  double gmin = 1e9, gmax = -1e9;
  for (int k = 0; k < m.npoints; ++k) gmin = std::min(gmin, m.points[k].gap), gmax = std::max(gmax, m.points[k].gap);
  EXPECT_NEAR(gmin, 0.0, 1e-14);
  EXPECT_NEAR(gmax, std::sin(ang), 1e-14);
}

TEST(PolyhedronContact, VertexIntoFace)
{
  // an octahedron's vertex pushed 0.01 into a cube's top face
  const ConvexBody a = place(make_box(2, 2, 2), Quat::Identity(), Vec3(0, 0, 0));
  const ConvexBody b = place(make_octahedron(0.5), Quat::Identity(), Vec3(0.1, 0.2, 1.49));
  ContactManifold m;
  ASSERT_TRUE(collide(a, b, 0.02, m));
  ASSERT_EQ(m.npoints, 1);
  EXPECT_NEAR(m.points[0].gap, -0.01, 1e-14);
  EXPECT_NEAR((m.points[0].x - Vec3(0.1, 0.2, 0.995)).norm(), 0.0, 1e-14);
}

TEST(PolyhedronContact, CrossedEdges)
{
  // two boxes whose edges cross at right angles, 0.02 apart
  const Quat qa(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()));
  const Quat qb(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitY()));
  const double r = std::sqrt(0.5);    // half diagonal of a unit square
  const ConvexBody a = place(make_box(3, 1, 1), qa, Vec3(0, 0, 0));
  const ConvexBody b = place(make_box(1, 3, 1), qb, Vec3(0, 0, 2 * r + 0.02));
  ContactManifold m;
  ASSERT_TRUE(collide(a, b, 0.05, m));
  ASSERT_EQ(m.npoints, 1);
  EXPECT_EQ(m.kind, ContactManifold::EDGE_EDGE);
  EXPECT_NEAR(m.points[0].gap, 0.02, 1e-12);
  EXPECT_NEAR((m.normal - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.points[0].x - Vec3(0, 0, r + 0.01)).norm(), 0.0, 1e-12);
}

TEST(PolyhedronContact, AVertexThroughTheRimGetsThePointNotTheLowestVertexBesideTheFace)
{
  // a ridge whose end vertex p dips 0.01 into a unit cube's top face near its rim (x = 0.5);
  // the ridge runs out beside the cube to a vertex 0.0101 below the top plane, the cell's
  // lowest along the normal but in no contact. The face axis wins (by the bias over the edge
  // axis); its clipped face misses p's depth, so a lone point is added: at p, where the cells
  // touch, not at the lowest vertex, where a point would hold nothing and let p sink
  const ConvexBody cube = convex_body(make_box(1, 1, 1), Vec3::Zero());
  const Vec3 p(0.45, 0, 0.49);
  const std::vector<Vec3> ridge = {p, Vec3(1.5, 0, 0.4899), Vec3(0.55, 0.3, 0.79), Vec3(0.55, -0.3, 0.79),
                                   Vec3(1.4, 0.3, 0.79), Vec3(1.4, -0.3, 0.79), Vec3(1.9, 0, 0.8)};
  Vec3 c = Vec3::Zero();
  for (const Vec3 &v : ridge) c += v / double(ridge.size());
  const ConvexBody a = convex_body(convex_hull(ridge), c);
  for (int swap = 0; swap < 2; ++swap) {
    ContactManifold m;
    ASSERT_TRUE(swap ? collide(cube, a, 0.001, m) : collide(a, cube, 0.001, m));
    EXPECT_NEAR(std::fabs(m.normal.z()), 1.0, 1e-12);
    double near_p = 1e9;
    for (int k = 0; k < m.npoints; ++k) {
      const ContactPoint &q = m.points[k];
      EXPECT_LE(depth_in(cube, q.x), 0.5 * std::fabs(q.gap) + 1e-12) << "point " << k << " swap " << swap;
      EXPECT_LE(depth_in(a, q.x), 0.5 * std::fabs(q.gap) + 1e-12) << "point " << k << " swap " << swap;
      near_p = std::min(near_p, (q.x - p).norm());
    }
    EXPECT_LT(near_p, 0.006);    // p, moved half its gap toward the face
  }
}

TEST(PolyhedronContact, RandomPairsGivePointsWhereTheCellsTouch)
{
  // every point lies within its gap (or, for the conservative rim point, the alert distance) of
  // both cells: a point away from the contact holds nothing and leaves the contact free
  Rng rng(5);
  const double alert = 0.05;
  int found = 0;
  for (int t = 0; t < 4000; ++t) {
    const ConvexBody a = place(make_box(1.2, 0.3, 0.5), random_rotation(rng), Vec3::Zero());
    const ConvexBody b = place(make_octahedron(0.4), random_rotation(rng), uniform(rng, 0.3, 1.1) * unit_vector(rng));
    ContactManifold m;
    if (!collide(a, b, alert, m)) continue;
    ++found;
    for (int k = 0; k < m.npoints; ++k) {
      const ContactPoint &q = m.points[k];
      const double bound = 0.5 * std::fabs(q.gap) + alert + 1e-12;
      EXPECT_LE(depth_in(a, q.x), bound) << "trial " << t << " point " << k;
      EXPECT_LE(depth_in(b, q.x), bound) << "trial " << t << " point " << k;
    }
  }
  EXPECT_GT(found, 500);
}

TEST(PolyhedronContact, RandomPairsAgreeWithTheSupportFunction)
{
  // a point's gap is never below the separation of the two bodies along the contact normal,
  // and the deepest point attains it (up to clipping at the reference face's rim)
  Rng rng(3);
  int found = 0, attained = 0;
  for (int t = 0; t < 2000; ++t) {
    std::vector<Vec3> pts;
    const Polyhedron pa = make_octahedron(0.5), pb = make_box(0.6, 0.7, 0.8);
    const ConvexBody a = place(pa, random_rotation(rng), Vec3::Zero());
    const ConvexBody b = place(pb, random_rotation(rng), uniform(rng, 0.6, 1.2) * unit_vector(rng));
    ContactManifold m;
    if (!collide(a, b, 0.1, m)) continue;
    ++found;
    double ha = -1e9, hb = 1e9;
    for (const Vec3 &v : a.vertices) ha = std::max(ha, m.normal.dot(v));
    for (const Vec3 &v : b.vertices) hb = std::min(hb, m.normal.dot(v));
    double gmin = 1e9;
    for (int k = 0; k < m.npoints; ++k) gmin = std::min(gmin, m.points[k].gap);
    EXPECT_GE(gmin, hb - ha - 1e-12) << "trial " << t;
    attained += std::fabs(gmin - (hb - ha)) < 1e-12;
  }
  EXPECT_GT(found, 300);
  EXPECT_GT(attained, 0.9 * found);
}

TEST(PolyhedronContact, PlaneTakesTheLowestFaceAsFourPoints)
{
  const ConvexBody b = place(make_box(1, 1, 1), Quat::Identity(), Vec3(0, 0, 0.5 + 1e-3));
  ContactManifold m;
  ASSERT_TRUE(plane_contact(Vec3::UnitZ(), 0.0, b, 0.01, m));
  EXPECT_EQ(m.npoints, 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m.points[k].gap, 1e-3, 1e-15);
  EXPECT_FALSE(plane_contact(Vec3::UnitZ(), 0.0, b, 1e-4, m));
}

namespace {

// the largest separation over face normals and *all* edge-pair axes is the signed distance
// (or minus the penetration depth) of two convex bodies; the pruned search must find it too.
// Random hulls of n points each, `trials` placements; returns how many interpenetrated. `flat`:
// lens-shaped hulls (a quarter as thick as wide, b turned at random), whose rims meet edge on
// edge.
int check_pruned_search(int n, int trials, unsigned seed, bool flat = false)
{
  Rng rng(seed);
  int deep = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<Vec3> pa, pb;
    for (int k = 0; k < n; ++k) pa.push_back(0.5 * unit_vector(rng)), pb.push_back(0.5 * unit_vector(rng));
    if (flat) {
      const Quat q = random_rotation(rng);
      for (Vec3 &v : pa) v.z() *= 0.25;
      for (Vec3 &v : pb) v.z() *= 0.25, v = q * v;
    }
    const Polyhedron ha = convex_hull(pa);
    const ConvexBody a = convex_body(ha, mass_properties(ha).centroid);
    const Vec3 xb = uniform(rng, 0.3, 1.1) * unit_vector(rng);
    Polyhedron hb = convex_hull(pb);
    for (Vec3 &v : hb.vertices) v += xb;
    const ConvexBody b = convex_body(hb, mass_properties(hb).centroid);
    auto sep = [&](const Vec3 &n) {
      double ha = -1e9, lb = 1e9;
      for (const Vec3 &v : a.vertices) ha = std::max(ha, n.dot(v));
      for (const Vec3 &v : b.vertices) lb = std::min(lb, n.dot(v));
      return lb - ha;
    };
    double best = -1e9;
    for (const Vec3 &n : a.normal) best = std::max(best, sep(n));
    for (const Vec3 &n : b.normal) best = std::max(best, sep(-n));
    for (const auto &ea : a.edges)
      for (const auto &eb : b.edges) {
        Vec3 n = (a.vertices[ea.b] - a.vertices[ea.a]).cross(b.vertices[eb.b] - b.vertices[eb.a]);
        if (n.norm() < 1e-9) continue;
        n.normalize();
        best = std::max({best, sep(n), sep(-n)});
      }
    ContactManifold m;
    if (!collide(a, b, 0.5, m)) {
      EXPECT_GT(best, 0.0) << n << " points, trial " << t;
      continue;
    }
    double gmin = 1e9;
    for (int k = 0; k < m.npoints; ++k) gmin = std::min(gmin, m.points[k].gap);
    if (best < 0) deep++;
    // the contact's deepest gap is never more than the separation (a contact must not start
    // late) and, interpenetrating, it is the penetration depth, within the face bias (1e-4 of
    // the size plus 5%)
    EXPECT_LE(gmin, best + 1e-12) << n << " points, trial " << t;
    if (best < 0.0) EXPECT_NEAR(gmin, best, 1e-3 + 0.06 * std::fabs(best)) << n << " points, trial " << t;
  }
  return deep;
}

}    // namespace

TEST(PolyhedronContact, GaussMapPruningKeepsTheSeparatingAxis)
{
  EXPECT_GT(check_pruned_search(12, 3000, 8), 100);
}

TEST(PolyhedronContact, GaussMapPruningKeepsTheSeparatingAxisOfCellsOfManyEdges)
{
  // the edge masks span one word of 64 edges of the other cell, two, four, or (beyond 256
  // edges) the pairs are tested one by one: hulls of 40, 80 and 100 points have about 114,
  // 234 and 294 edges
  for (int n : {40, 80, 100}) {
    const Polyhedron h = [&] {
      Rng rng(1);
      std::vector<Vec3> p;
      for (int k = 0; k < n; ++k) p.push_back(unit_vector(rng));
      return convex_hull(p);
    }();
    const int nedges = int(convex_body(h, Vec3::Zero()).edges.size());
    EXPECT_GT(nedges, n == 40 ? 64 : n == 80 ? 128 : 256) << n;
    EXPECT_GT(check_pruned_search(n, n == 40 ? 150 : 40, 9, true), n == 40 ? 8 : 2) << n;
  }
}

namespace {
// two random hulls of n points about their centroids: b approaches a along dir while both turn
// by `spin` radians per step, as two cells between steps; `thickness` < 1 flattens both into
// lenses, whose rims meet edge on edge
struct ApproachingPair {
  ConvexBody a0, b0;
  Vec3 dir, spin_a, spin_b;
  Quat qa, qb;
  ApproachingPair(Rng &rng, int n, double spin, double thickness = 1.0)
  {
    std::vector<Vec3> pa, pb;
    for (int k = 0; k < n; ++k) pa.push_back(0.5 * unit_vector(rng)), pb.push_back(0.5 * unit_vector(rng));
    for (Vec3 &v : pa) v.z() *= thickness;
    for (Vec3 &v : pb) v.z() *= thickness;
    const Polyhedron ha = convex_hull(pa), hb = convex_hull(pb);
    a0 = convex_body(transformed(ha, Quat::Identity(), -mass_properties(ha).centroid), Vec3::Zero());
    b0 = convex_body(transformed(hb, Quat::Identity(), -mass_properties(hb).centroid), Vec3::Zero());
    dir = unit_vector(rng), spin_a = spin * unit_vector(rng), spin_b = spin * unit_vector(rng);
    qa = random_rotation(rng), qb = random_rotation(rng);
  }
  // a at the origin (or at `at`), b at `distance` along dir from it
  void place_at(double distance, ConvexBody &a, ConvexBody &b, const Vec3 &at = Vec3::Zero()) const
  {
    bcm::place(a0, qa.toRotationMatrix(), at, a);
    bcm::place(b0, qb.toRotationMatrix(), at + distance * dir, b);
  }
  void turn()
  {
    qa = (Quat(Eigen::AngleAxisd(spin_a.norm(), spin_a.normalized())) * qa).normalized();
    qb = (Quat(Eigen::AngleAxisd(spin_b.norm(), spin_b.normalized())) * qb).normalized();
  }
};
}    // namespace

TEST(PolyhedronContact, ALastSeparatingFeatureRejectsOnlyWhatTheFullTestRejects)
{
  // random hulls brought together in small steps, turning, as cells between two steps: the face
  // or edge pair that separated them at one step, when it still separates them, rejects the pair
  // exactly when the full test would; and it does reject most steps before they touch
  Rng rng(21);
  const double alert = 0.02;
  int separated = 0, rejected = 0, touched = 0;
  for (int t = 0; t < 200; ++t) {
    ApproachingPair pair(rng, 12, 0.01);
    SeparatingFeature last;
    ConvexBody a, b;
    for (int step = 0; step < 150; ++step) {
      // b from 1.2 apart towards a by 0.005 per step
      pair.place_at(1.2 - 0.005 * step, a, b);
      const bool cached = step > 0 && still_separated(a, b, last, alert);
      ContactManifold m;
      const bool contact = collide(a, b, alert, m, &last);
      if (cached) EXPECT_FALSE(contact) << "trial " << t << " step " << step;
      if (!contact && last.kind != SeparatingFeature::NONE) {
        EXPECT_TRUE(still_separated(a, b, last, alert)) << "trial " << t << " step " << step;
        separated++;
        rejected += cached;
      }
      touched += contact;
      pair.turn();
    }
  }
  EXPECT_GT(touched, 1000);
  EXPECT_GT(rejected, 0.8 * separated);
  std::printf("separated by a face or edge pair %d steps, of them rejected by the last one %d; in contact %d\n",
              separated, rejected, touched);
}

namespace {
// the same contact, bit for bit
void expect_same_manifold(bool ca, const ContactManifold &ma, bool cb, const ContactManifold &mb, int t, int step)
{
  ASSERT_EQ(ca, cb) << "trial " << t << " step " << step;
  if (!ca) return;
  ASSERT_EQ(ma.npoints, mb.npoints) << "trial " << t << " step " << step;
  EXPECT_EQ(ma.kind, mb.kind) << "trial " << t << " step " << step;
  EXPECT_TRUE(ma.normal == mb.normal) << "trial " << t << " step " << step;
  for (int k = 0; k < ma.npoints; ++k) {
    EXPECT_TRUE(ma.points[k].x == mb.points[k].x) << "trial " << t << " step " << step;
    EXPECT_EQ(ma.points[k].gap, mb.points[k].gap) << "trial " << t << " step " << step;
  }
}
}    // namespace

TEST(PolyhedronContact, TheLastTestsFacesTriedFirstChangeNotTheContact)
{
  // random hulls pushed into each other, turning: the contact found with the faces kept from the
  // last step, or with any face indices, is the one a fresh test finds
  Rng rng(5);
  const double alert = 0.02;
  int contacts = 0, hinted = 0;
  for (int t = 0; t < 100; ++t) {
    ApproachingPair pair(rng, 16, 0.02);
    SeparatingFeature last;
    ConvexBody a, b;
    for (int step = 0; step < 120; ++step) {
      pair.place_at(1.0 - 0.005 * step, a, b);
      ContactManifold fresh, kept, any;
      const bool cf = collide(a, b, alert, fresh);
      hinted += last.face_a >= 0;
      const bool ck = collide(a, b, alert, kept, &last);
      SeparatingFeature arbitrary;
      arbitrary.face_a = std::int16_t(uniform(rng, 0.0, 1.5 * a.faces.size()));    // beyond the faces too
      arbitrary.face_b = std::int16_t(uniform(rng, 0.0, 1.5 * b.faces.size()));
      const bool ca = collide(a, b, alert, any, &arbitrary);
      expect_same_manifold(cf, fresh, ck, kept, t, step);
      expect_same_manifold(cf, fresh, ca, any, t, step);
      contacts += cf;
      pair.turn();
    }
  }
  EXPECT_GT(contacts, 2000);
  EXPECT_GT(hinted, 2000);

  // two faces of a cube equally near a cube at its edge: the lower index is the reference face,
  // whichever was tried first
  const ConvexBody c = place(make_box(1, 1, 1), Quat::Identity(), Vec3::Zero());
  const ConvexBody d = place(make_box(1, 1, 1), Quat::Identity(), Vec3(1.01, 1.01, 0.3));
  ContactManifold fresh;
  ASSERT_TRUE(collide(c, d, 0.05, fresh));
  for (int f = 0; f < int(c.faces.size()); ++f)
    for (int g = 0; g < int(d.faces.size()); ++g) {
      SeparatingFeature hint;
      hint.face_a = std::int16_t(f), hint.face_b = std::int16_t(g);
      ContactManifold m;
      const bool touching = collide(c, d, 0.05, m, &hint);
      expect_same_manifold(true, fresh, touching, m, f, g);
    }
}

TEST(PolyhedronContact, EdgesThatCannotSeparateLeftOutChangeNotTheContact)
{
  // the edge search leaves out the edges whose pairs cannot separate the cells by more than the
  // face axes do (the ball inside the other cell bounds that); a cell whose ball is unknown
  // (inradius < 0) has its edges searched in full, with no shortcut from the clipped face's
  // bound either: both give the same contact and the same separating feature, bit for bit,
  // over random hulls pushed into each other while turning
  Rng rng(13);
  const double alert = 0.02;
  int contacts = 0, edge_contacts = 0, edge_separated = 0;
  for (int t = 0; t < 300; ++t) {
    ApproachingPair pair(rng, 16, 0.02, t % 3 ? 1.0 : 0.25);
    ConvexBody a, b;
    for (int step = 0; step < 120; ++step) {
      pair.place_at(1.0 - 0.005 * step, a, b);
      ConvexBody a_full = a, b_full = b;
      a_full.inradius = b_full.inradius = -1.0;
      ContactManifold pruned, full;
      SeparatingFeature fp, ff;
      const bool cp = collide(a, b, alert, pruned, &fp);
      const bool cf = collide(a_full, b_full, alert, full, &ff);
      expect_same_manifold(cf, full, cp, pruned, t, step);
      EXPECT_TRUE(fp.kind == ff.kind && fp.i == ff.i && fp.j == ff.j && fp.face_a == ff.face_a && fp.face_b == ff.face_b)
          << "trial " << t << " step " << step;
      contacts += cf;
      edge_contacts += cf && full.kind == ContactManifold::EDGE_EDGE;
      edge_separated += ff.kind == SeparatingFeature::EDGES;
    }
  }
  EXPECT_GT(contacts, 5000);
  EXPECT_GT(edge_contacts, 100);
  EXPECT_GT(edge_separated, 100);
}

TEST(ConvexBody, PlacedFromItsBodyFrameIsTheBodyBuiltWhereItIs)
{
  // what the detection uses at every step (place) against building the placed shape anew
  Rng rng(21);
  for (int t = 0; t < 50; ++t) {
    std::vector<Vec3> pts;
    for (int k = 0; k < 20; ++k) pts.push_back(0.5 * unit_vector(rng));
    Polyhedron hull = convex_hull(pts);
    const Vec3 c0 = mass_properties(hull).centroid;
    for (Vec3 &v : hull.vertices) v -= c0;
    const ConvexBody body = convex_body(hull, Vec3::Zero());
    const Quat q = random_rotation(rng);
    const Vec3 x = uniform(rng, 0.0, 3.0) * unit_vector(rng);
    const ConvexBody built = convex_body(transformed(hull, q, x), x);
    ConvexBody placed = built;    // arrays of the right size already: reused
    if (t % 2) placed = ConvexBody();
    place(body, q.toRotationMatrix(), x, placed);
    ASSERT_EQ(placed.vertices.size(), built.vertices.size());
    ASSERT_EQ(placed.edges.size(), built.edges.size());
    EXPECT_EQ(placed.faces, built.faces);
    for (std::size_t k = 0; k < built.vertices.size(); ++k)
      EXPECT_LT((placed.vertices[k] - built.vertices[k]).norm(), 1e-13);
    for (std::size_t f = 0; f < built.faces.size(); ++f) {
      EXPECT_LT((placed.normal[f] - built.normal[f]).norm(), 1e-13);
      EXPECT_NEAR(placed.offset[f], built.offset[f], 1e-13);    // |x| up to 3
      EXPECT_NEAR(placed.area[f], built.area[f], 1e-14);
    }
    for (std::size_t k = 0; k < built.edges.size(); ++k) {
      const auto &e = placed.edges[k], &g = built.edges[k];
      EXPECT_TRUE(e.a == g.a && e.b == g.b && e.fa == g.fa && e.fb == g.fb);
      EXPECT_LT((e.dir - g.dir).norm(), 1e-14);
      EXPECT_LT((e.arc - g.arc).norm(), 1e-13);
    }
    EXPECT_LT((placed.center - x).norm(), 1e-15);
    EXPECT_NEAR(placed.radius, built.radius, 1e-14);
    EXPECT_NEAR(placed.inradius, built.inradius, 1e-13);

    // placed once, then moved (the same cell in the same slot at the next step): what place
    // gives there, bit for bit
    const Quat q2 = random_rotation(rng);
    const Vec3 x2 = uniform(rng, 0.0, 3.0) * unit_vector(rng);
    ConvexBody moved = placed, fresh;
    move_placed(body, q2.toRotationMatrix(), x2, moved);
    place(body, q2.toRotationMatrix(), x2, fresh);
    EXPECT_EQ(moved.faces, fresh.faces);
    EXPECT_EQ(moved.area, fresh.area);
    EXPECT_TRUE(moved.vertices == fresh.vertices);
    EXPECT_TRUE(moved.normal == fresh.normal);
    EXPECT_EQ(moved.offset, fresh.offset);
    ASSERT_EQ(moved.edges.size(), fresh.edges.size());
    for (std::size_t k = 0; k < fresh.edges.size(); ++k) {
      const auto &e = moved.edges[k], &g = fresh.edges[k];
      EXPECT_TRUE(e.a == g.a && e.b == g.b && e.fa == g.fa && e.fb == g.fb && e.dir == g.dir && e.arc == g.arc);
    }
    EXPECT_TRUE(moved.center == fresh.center);
    EXPECT_EQ(moved.radius, fresh.radius);
    EXPECT_EQ(moved.inradius, fresh.inradius);
  }
}

TEST(ConvexBody, TheInradiusIsTheNearestFacePlaneFromTheCenter)
{
  EXPECT_NEAR(convex_body(make_box(1, 2, 3), Vec3::Zero()).inradius, 0.5, 1e-15);
  EXPECT_NEAR(convex_body(make_box(1, 2, 3), Vec3(0.1, -0.8, 0.0)).inradius, 0.2, 1e-15);
  EXPECT_LT(convex_body(make_box(1, 1, 1), Vec3(0.7, 0.0, 0.0)).inradius, 0.0);    // outside
}

TEST(ConvexBody, DepthInIsTheDepthInsideAndALowerBoundOfTheDistanceOutside)
{
  const ConvexBody cube = convex_body(make_box(1, 1, 1), Vec3::Zero());
  EXPECT_NEAR(depth_in(cube, Vec3::Zero()), -0.5, 1e-15);
  EXPECT_NEAR(depth_in(cube, Vec3(0.4, -0.1, 0.2)), -0.1, 1e-15);    // nearest face x = 0.5
  EXPECT_NEAR(depth_in(cube, Vec3(0.7, 0, 0)), 0.2, 1e-15);
  // beside an edge: 0.2 from both face planes, 0.2 sqrt(2) from the cube
  EXPECT_NEAR(depth_in(cube, Vec3(0.7, 0.7, 0)), 0.2, 1e-15);
  // with a stop: the depth itself when it is at most the stop, else some value above the stop
  EXPECT_EQ(depth_in(cube, Vec3(0.4, -0.1, 0.2), 0.0), depth_in(cube, Vec3(0.4, -0.1, 0.2)));
  EXPECT_GT(depth_in(cube, Vec3(0.4, -0.1, 0.2), -0.2), -0.2);
  EXPECT_GT(depth_in(cube, Vec3(0.7, 0, 0), 0.0), 0.0);
}

TEST(PolyhedronContact, TheReferenceFaceIsTheBestFaceOfAFullSearch)
{
  // random hulls in contact: a face contact's normal is that of the face (the first of the
  // largest) that a search over every face and every vertex of the other cell finds; the
  // search inside collide leaves a face as soon as it can no longer be the answer
  Rng rng(8);
  auto best = [](const ConvexBody &a, const ConvexBody &b) {
    int face = -1;
    double sep = -1e300;
    for (int f = 0; f < int(a.normal.size()); ++f) {
      double s = 1e300;
      for (const Vec3 &v : b.vertices) s = std::min(s, a.normal[f].dot(v));
      if (s - a.offset[f] > sep) sep = s - a.offset[f], face = f;
    }
    return face;
  };
  int faces = 0;
  for (int t = 0; t < 3000; ++t) {
    std::vector<Vec3> pa, pb;
    for (int k = 0; k < 14; ++k) pa.push_back(0.5 * unit_vector(rng)), pb.push_back(0.5 * unit_vector(rng));
    const ConvexBody a = place(convex_hull(pa), random_rotation(rng), Vec3::Zero());
    const ConvexBody b = place(convex_hull(pb), random_rotation(rng), uniform(rng, 0.5, 1.0) * unit_vector(rng));
    ContactManifold m;
    if (!collide(a, b, 0.02, m)) continue;
    if (m.kind == ContactManifold::FACE_A) {
      EXPECT_EQ((m.normal - a.normal[best(a, b)]).norm(), 0.0) << "trial " << t;
      faces++;
    } else if (m.kind == ContactManifold::FACE_B) {
      EXPECT_EQ((m.normal + b.normal[best(b, a)]).norm(), 0.0) << "trial " << t;
      faces++;
    }
  }
  EXPECT_GT(faces, 1000);
}

TEST(PolyhedronContact, FacesSunkIntoEachOtherSkipNoEdgePairThatSeparatesMore)
{
  // Two halves of a hull that shared a face, as the cells of a broken bond: one tilted by up to
  // 1 rad about a point of the face, shifted along it, and sunk into the other by up to 2% of
  // the size (or kept apart by up to 1%): from faces flat on each other to rims meeting edge on
  // edge. collide leaves the edge pairs out when the clipped face
  // shows that none can separate the cells by more than the face does; the contact and the
  // separating feature are those of the full search, bit for bit, over contacts of both kinds
  Rng rng(31);
  const double alert = 0.02;
  int face_contacts = 0, edge_contacts = 0, sunk = 0;
  for (int t = 0; t < 400; ++t) {
    std::vector<Vec3> top, bottom;
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * M_PI * (k + uniform(rng, -0.3, 0.3)) / 8.0;
      const Vec3 rim(0.5 * std::cos(phi), 0.5 * std::sin(phi), 0.0);
      top.push_back(rim), bottom.push_back(rim);
    }
    for (int k = 0; k < 10; ++k) {
      Vec3 u = unit_vector(rng);
      u.z() = std::fabs(u.z()) + 0.05;
      top.push_back(0.5 * u);
      bottom.push_back(Vec3(0.5 * u.x(), 0.5 * u.y(), -0.5 * u.z()));
    }
    const Polyhedron ha = convex_hull(top), hb0 = convex_hull(bottom);
    const double scale = std::pow(10.0, uniform(rng, -3.0, 0.0));    // tilts of 1e-4 to 1 rad
    const Vec3 pivot(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), 0.0);
    const Quat tilt(Eigen::AngleAxisd(scale * uniform(rng, 0.0, 1.0), Vec3(unit_vector(rng).x(), unit_vector(rng).y(), 0.0).normalized()));
    const double depth = uniform(rng, -0.01, 0.02);
    const double slide = t % 2 ? 0.05 : 0.5;
    const Vec3 shift(uniform(rng, -slide, slide), uniform(rng, -slide, slide), depth);
    Polyhedron hb = hb0;
    for (Vec3 &v : hb.vertices) v = tilt * (v - pivot) + pivot + shift;
    const ConvexBody a = convex_body(ha, mass_properties(ha).centroid);
    const ConvexBody b = convex_body(hb, mass_properties(hb).centroid);
    ASSERT_GE(a.inradius, 0.0);
    ASSERT_GE(b.inradius, 0.0);
    ConvexBody a_full = a, b_full = b;
    a_full.inradius = b_full.inradius = -1.0;
    for (const bool swapped : {false, true}) {
      ContactManifold fast, full;
      SeparatingFeature ff, fs;
      const bool cs = swapped ? collide(b, a, alert, fast, &fs) : collide(a, b, alert, fast, &fs);
      const bool cf = swapped ? collide(b_full, a_full, alert, full, &ff) : collide(a_full, b_full, alert, full, &ff);
      expect_same_manifold(cf, full, cs, fast, t, swapped);
      EXPECT_TRUE(fs.kind == ff.kind && fs.i == ff.i && fs.j == ff.j && fs.face_a == ff.face_a && fs.face_b == ff.face_b)
          << "trial " << t;
      if (!cf) continue;
      face_contacts += full.kind != ContactManifold::EDGE_EDGE;
      edge_contacts += full.kind == ContactManifold::EDGE_EDGE;
      sunk += depth > 0.0;
    }
  }
  EXPECT_GT(face_contacts, 400);
  EXPECT_GT(edge_contacts, 10);
  EXPECT_GT(sunk, 300);
  std::printf("face contacts %d, edge contacts %d, sunk in %d\n", face_contacts, edge_contacts, sunk);
}

TEST(ConvexBody, AVertexMovesNoFartherThanItsTravel)
{
  // a point at the bounding radius, square to the turn's axis, moves by the travel exactly when
  // the body only turns, and by the shift when it only moves; every vertex of a random body,
  // moved and turned at random, by at most the travel
  const Quat q0 = Quat::Identity();
  for (double angle : {1e-9, 1e-4, 0.3, 2.0, 3.1}) {
    const Quat q1(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
    const Vec3 x(0.7, 0.0, 0.0);
    EXPECT_NEAR(vertex_travel(Vec3::Zero(), q0, Vec3::Zero(), q1, 0.7), (q1 * x - x).norm(), 1e-15 * (1.0 + angle));
    EXPECT_NEAR(vertex_travel(Vec3::Zero(), q0, Vec3::Zero(), q1, 0.7), 1.4 * std::sin(0.5 * angle), 1e-15);
    // (the quaternion's sign does not matter)
    EXPECT_NEAR(vertex_travel(Vec3::Zero(), q0, Vec3::Zero(), Quat(-q1.coeffs()), 0.7), 1.4 * std::sin(0.5 * angle), 1e-15);
  }
  EXPECT_EQ(vertex_travel(Vec3(1, 2, 3), q0, Vec3(1, 2, 3.5), q0, 0.7), 0.5);
  Rng rng(8);
  for (int t = 0; t < 200; ++t) {
    std::vector<Vec3> pts;
    for (int k = 0; k < 12; ++k) pts.push_back(0.5 * unit_vector(rng));
    const Polyhedron hull = convex_hull(pts);
    const ConvexBody body = convex_body(transformed(hull, Quat::Identity(), -mass_properties(hull).centroid), Vec3::Zero());
    const Quat qa = random_rotation(rng);
    const Quat qb = t % 2 ? random_rotation(rng) : (Quat(Eigen::AngleAxisd(1e-3 * t, unit_vector(rng))) * qa).normalized();
    const Vec3 xa = unit_vector(rng), xb = xa + uniform(rng, 0.0, 0.01) * unit_vector(rng);
    ConvexBody a, b;
    bcm::place(body, qa.toRotationMatrix(), xa, a);
    bcm::place(body, qb.toRotationMatrix(), xb, b);
    const double travel = vertex_travel(xa, qa, xb, qb, body.radius);
    double farthest = 0.0;
    for (std::size_t k = 0; k < a.vertices.size(); ++k) farthest = std::max(farthest, (b.vertices[k] - a.vertices[k]).norm());
    EXPECT_LE(farthest, travel + 1e-15) << "trial " << t;
    EXPECT_GT(farthest, 0.5 * travel) << "trial " << t;
  }
}

TEST(PolyhedronContact, ASeparationBoundCarriedOverByTheTravelChangesNotTheContact)
{
  // random hulls brought into contact, pressed slowly further while turning, as cells in
  // contact from step to step, then pulled apart, the two drifting together by 1e-3 a step:
  // with the travel of each cell's vertices in the other's frame summed from call to call (what
  // fix bcm/nscd passes), the contact found with the separation bounds kept is the fresh test's,
  // bit for bit, and the bounds leave out the edge search at many steps and most searches of a
  // cell's faces. A travel that leaves the motion out (always 0) leaves out searches that
  // mattered once the cells part: the contact then differs at some steps.
  Rng rng(17);
  const double alert = 0.02;
  int contacts = 0, bounded = 0, faces_bounded = 0, edge_contacts = 0, wrong = 0, wrong_bounded = 0;
  for (int t = 0; t < 200; ++t) {
    ApproachingPair pair(rng, 12 + t % 8, 2e-5, t % 3 ? 1.0 : 0.3);    // 2e-5 radians a step
    const Vec3 drift = 1e-3 * unit_vector(rng);
    SeparatingFeature kept, stale;
    SeparationBound bound, stale_bound;    // the latter's travel stays 0
    ConvexBody a, b;
    double distance = 1.1;
    int touched_at = -1;    // 3 steps before they first interpenetrate
    Vec3 x_last = Vec3::Zero();
    Quat q_last = Quat::Identity();
    for (int step = 0; step < 400; ++step) {
      // 2e-3 a step until 2 steps after they interpenetrate, then 2e-6 for 100 steps, then back by 2e-3
      const int since = touched_at < 0 ? 0 : step - touched_at;
      distance += since < 5 ? -2e-3 : since < 105 ? -2e-6 : 2e-3;
      pair.place_at(distance, a, b, step * drift);
      // b's pose in a's frame
      const Vec3 x = pair.qa.conjugate() * (distance * pair.dir);
      const Quat q = pair.qa.conjugate() * pair.qb;
      if (step > 0) {
        bound.travel += vertex_travel(x_last, q_last, x, q, pair.b0.radius);
        // a's pose in b's frame
        bound.travel_of_a += vertex_travel(-(q_last.conjugate() * x_last), q_last.conjugate(), -(q.conjugate() * x),
                                           q.conjugate(), pair.a0.radius);
      }
      x_last = x, q_last = q;
      ContactManifold fresh, with_bound, with_stale;
      const bool cf = collide(a, b, alert, fresh);
      if (cf && touched_at < 0 && fresh.points[0].gap < 0.0) touched_at = step - 3;
      if (!cf && since > 105) break;
      const bool ck = collide(a, b, alert, with_bound, &kept, &bound);
      expect_same_manifold(cf, fresh, ck, with_bound, t, step);
      contacts += cf;
      bounded += bound.edges_used;
      faces_bounded += bound.faces_used;
      edge_contacts += cf && fresh.kind == ContactManifold::EDGE_EDGE;
      const bool cs = collide(a, b, alert, with_stale, &stale, &stale_bound);
      const bool differs = cs != cf || (cf && (with_stale.kind != fresh.kind || with_stale.npoints != fresh.npoints ||
                                               !(with_stale.normal == fresh.normal)));
      wrong += differs;
      wrong_bounded += differs && (stale_bound.edges_used || stale_bound.faces_used > 0);
      pair.turn();
    }
  }
  EXPECT_GT(contacts, 5000);
  EXPECT_GT(edge_contacts, 100);
  EXPECT_GT(bounded, 200);
  EXPECT_GT(faces_bounded, contacts);
  EXPECT_GT(wrong, 0);
  EXPECT_EQ(wrong, wrong_bounded);
  std::printf("in contact %d steps (%d edge on edge), edge search left out by the bound %d, a cell's face search %d; "
              "with a travel of 0, %d contacts differ\n", contacts, edge_contacts, bounded, faces_bounded, wrong);
}
