// The points of a bonded face: the corners of the face two cubes share, with zero gap, the
// face's area and centroid; a face opened by d has every gap d, and the opening of each pair of
// corners is the shift of one cell from where the faces were glued; the corners that carry a
// bond stay the same however it opens.
#include "core/bond_face.h"
#include "core/convex_hull.h"
#include "core/primitives.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

using namespace bcm;

namespace {
int face_with_normal(const ConvexBody &b, const Vec3 &n)
{
  for (std::size_t f = 0; f < b.normal.size(); f++)
    if (b.normal[f].dot(n) > 0.999) return int(f);
  return -1;
}
// a prism of unit length along x from x0, on a regular hexagon of unit radius turned by phase
ConvexBody prism(double x0, const std::vector<double> &angles)
{
  std::vector<Vec3> p;
  for (const double t : angles)
    for (const double x : {x0, x0 + 1.0}) p.emplace_back(x, std::cos(t), std::sin(t));
  return convex_body(convex_hull(p), Vec3(x0 + 0.5, 0.0, 0.0));
}
ConvexBody hexagonal_prism(double x0, double phase)
{
  std::vector<double> angles;
  for (int k = 0; k < 6; k++) angles.push_back(2.0 * M_PI * k / 6.0 + phase);
  return prism(x0, angles);
}
}    // namespace

TEST(BondFace, CornersOfTheSharedFace)
{
  for (const double opening : {0.0, 1e-3}) {
    const Polyhedron box = make_box(2.0, 1.0, 1.0);
    const ConvexBody a = convex_body(transformed(box, Quat::Identity(), Vec3::Zero()), Vec3::Zero());
    const Vec3 cb(2.0 + opening, 0.0, 0.0);
    const ConvexBody b = convex_body(transformed(box, Quat::Identity(), cb), cb);
    const int fa = face_with_normal(a, Vec3::UnitX()), fb = face_with_normal(b, -Vec3::UnitX());
    ASSERT_GE(fa, 0);
    ASSERT_GE(fb, 0);
    const BondFace f = bond_face(a, b, bond_corners(a, fa, b, fb));
    EXPECT_EQ(f.points.npoints, 4);
    EXPECT_NEAR(f.area, 1.0, 1e-14);
    EXPECT_NEAR((f.points.normal - Vec3::UnitX()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.center - Vec3(1.0 + 0.5 * opening, 0.0, 0.0)).norm(), 0.0, 1e-14);
    for (int k = 0; k < 4; k++) {
      EXPECT_NEAR(f.points.points[k].gap, opening, 1e-14);
      EXPECT_NEAR(std::fabs(f.points.points[k].x.y()), 0.5, 1e-14);
      EXPECT_NEAR(std::fabs(f.points.points[k].x.z()), 0.5, 1e-14);
    }
  }
}

TEST(BondFace, OpeningIsTheShiftOfTheCoincidentCorners)
{
  // b moved by (d, s, 0) from where the faces were glued: every pair of corners is apart by it
  const Vec3 shift(2e-4, -3e-4, 0.0);
  const Polyhedron box = make_box(2.0, 1.0, 1.0);
  const ConvexBody a = convex_body(transformed(box, Quat::Identity(), Vec3::Zero()), Vec3::Zero());
  const Vec3 cb = Vec3(2.0, 0.0, 0.0) + shift;
  const ConvexBody b = convex_body(transformed(box, Quat::Identity(), cb), cb);
  const BondFace f = bond_face(a, b, bond_corners(a, face_with_normal(a, Vec3::UnitX()), b, face_with_normal(b, -Vec3::UnitX())));
  ASSERT_EQ(f.points.npoints, 4);
  for (int k = 0; k < 4; k++) {
    EXPECT_NEAR((f.opening[k] - shift).norm(), 0.0, 1e-14);
    EXPECT_NEAR(f.points.points[k].gap, shift.x(), 1e-14);
    // the point midway between the two corners
    EXPECT_NEAR(f.points.points[k].x.x(), 1.0 + 0.5 * shift.x(), 1e-14);
  }
}

TEST(BondFace, TheSameCornersCarryTheBondHoweverItOpens)
{
  // two hexagonal prisms glued on a hexagon in the plane x = 0: 4 of its 6 corners carry the
  // bond; b turned about the y axis opens the face unevenly, and the same 4 still carry it, each
  // apart from a's by the turn's displacement of that corner
  const ConvexBody a = hexagonal_prism(-1.0, 0.1), b0 = hexagonal_prism(0.0, 0.1);
  const int fa = face_with_normal(a, Vec3::UnitX()), fb = face_with_normal(b0, -Vec3::UnitX());
  ASSERT_GE(fa, 0);
  ASSERT_GE(fb, 0);
  ASSERT_EQ(a.faces[fa].size(), 6u);
  const BondCorners c = bond_corners(a, fa, b0, fb);
  ASSERT_EQ(c.npoints, 4);
  for (int k = 0; k < 4; k++) EXPECT_EQ((a.vertices[c.va[k]] - b0.vertices[c.vb[k]]).norm(), 0.0);
  const double area = bond_face(a, b0, c).area;
  for (const double angle : {1e-4, -1e-4}) {
    const Quat q(Eigen::AngleAxisd(angle, Vec3::UnitY()));
    ConvexBody b;
    place(b0, q.toRotationMatrix(), Vec3::Zero(), b);
    const BondCorners again = bond_corners(a, fa, b, fb);
    const BondFace f = bond_face(a, b, c);
    EXPECT_EQ(f.area, area);
    double smallest = 1e300, largest = -1e300;
    for (int k = 0; k < 4; k++) {
      EXPECT_EQ(again.va[k], c.va[k]);
      EXPECT_EQ(again.vb[k], c.vb[k]);
      const Vec3 &x = a.vertices[c.va[k]];
      EXPECT_NEAR((f.opening[k] - (q * x - x)).norm(), 0.0, 1e-15);
      EXPECT_NEAR(f.points.points[k].gap, (q * x - x).x(), 1e-15);
      smallest = std::min(smallest, f.points.points[k].gap);
      largest = std::max(largest, f.points.points[k].gap);
    }
    EXPECT_GT(largest - smallest, 1e-5);    // the face did open unevenly
  }
}

TEST(BondFace, CornersChosenInTheBodyFrameDoNotDependOnThePose)
{
  // a regular hexagon has several sets of 4 corners spanning the same area: which one the
  // placed face gives is round-off, so the choice is made on the cell in its body frame
  const ConvexBody a0 = hexagonal_prism(-1.0, 0.0), b0 = hexagonal_prism(0.0, 0.0);
  const int fa = face_with_normal(a0, Vec3::UnitX()), fb = face_with_normal(b0, -Vec3::UnitX());
  ASSERT_GE(fa, 0);
  ASSERT_GE(fb, 0);
  const BondCorners reference = bond_corners(a0, fa, b0, fb);
  ASSERT_EQ(reference.npoints, 4);
  int differ_placed = 0;
  for (int n = 0; n < 200; n++) {
    // the pair turned and moved together: the same bond in another pose
    const Quat q = Quat(Eigen::AngleAxisd(0.1 + 0.37 * n, Vec3(1.0, 0.3 * n, -0.7).normalized()));
    const Vec3 x(1e-3 * n, -2e-3 * n, 3e-3);
    ConvexBody a, b;
    place(a0, q.toRotationMatrix(), x, a);
    place(b0, q.toRotationMatrix(), x, b);
    const BondCorners framed = bond_corners(a, fa, b, fb, &a0), placed = bond_corners(a, fa, b, fb);
    bool same = true;
    for (int k = 0; k < 4; k++) {
      EXPECT_EQ(framed.va[k], reference.va[k]);
      EXPECT_EQ(framed.vb[k], reference.vb[k]);
      // b's vertex is the one coincident with a's in this pose
      EXPECT_LT((a.vertices[framed.va[k]] - b.vertices[framed.vb[k]]).norm(), 1e-12);
      same = same && placed.va[k] == reference.va[k];
    }
    differ_placed += !same;
  }
  // the placed face alone tips the tie in some poses (what the body frame is for)
  std::printf("[ corners ] the placed face chose other corners in %d of 200 poses\n", differ_placed);
  EXPECT_GT(differ_placed, 0);
}

TEST(BondFace, AFaceSlidByMoreThanItsShortestEdgePairsItsCornersAsGlued)
{
  // a square face with one corner cut by an edge of 1e-4 (a Voronoi face can have such edges),
  // b slid along that edge by 0.6 of it either way: b's vertex nearest to the corner at one end
  // of the edge is the other end's, but each corner must pair with its own, the opening of every
  // corner being the slide
  const double cut = 1e-4;
  const std::vector<double> angles = {0.25 * M_PI, 0.75 * M_PI, 1.25 * M_PI, 1.75 * M_PI, 1.75 * M_PI + cut};
  const ConvexBody a = prism(-1.0, angles), b0 = prism(0.0, angles);
  const int fa = face_with_normal(a, Vec3::UnitX()), fb = face_with_normal(b0, -Vec3::UnitX());
  ASSERT_GE(fa, 0);
  ASSERT_GE(fb, 0);
  ASSERT_EQ(a.faces[fa].size(), 5u);
  const Vec3 edge = Vec3(0.0, std::cos(angles[4]), std::sin(angles[4])) - Vec3(0.0, std::cos(angles[3]), std::sin(angles[3]));
  int ends_paired = 0;
  for (const double along : {0.6, -0.6}) {
    const Vec3 slide = along * edge + Vec3(2e-5, 0.0, 0.0);    // and opened by a fifth of the edge
    ConvexBody b;
    place(b0, Mat3::Identity(), slide, b);
    const BondCorners c = bond_corners(a, fa, b, fb);
    const BondFace f = bond_face(a, b, c);
    ASSERT_EQ(f.points.npoints, 4);
    for (int k = 0; k < 4; k++) {
      EXPECT_NEAR((f.opening[k] - slide).norm(), 0.0, 1e-15) << "corner " << k << ", slide " << along;
      const Vec3 &x = a.vertices[c.va[k]];
      // the corner is an end of the short edge, and b's other end is nearer to it than its own
      if (x.y() > 0.0 && x.z() < 0.0) {
        double nearest = 1e300;
        for (int u : b.faces[fb]) nearest = std::min(nearest, (b.vertices[u] - x).norm());
        ends_paired += nearest < (b.vertices[c.vb[k]] - x).norm();
      }
    }
  }
  EXPECT_EQ(ends_paired, 1);    // one of the two slides moves the other end onto the corner
}
