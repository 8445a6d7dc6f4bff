// The points of a bonded face: the corners of the face two cubes share, with zero gap, the
// face's area and centroid; a face opened by d has every gap d, and the opening of each pair of
// corners is the shift of one cell from where the faces were glued.
#include "core/bond_face.h"
#include "core/primitives.h"

#include <gtest/gtest.h>

using namespace bcm;

namespace {
int face_with_normal(const ConvexBody &b, const Vec3 &n)
{
  for (std::size_t f = 0; f < b.normal.size(); f++)
    if (b.normal[f].dot(n) > 0.999) return int(f);
  return -1;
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
    const BondFace f = bond_face(a, fa, b, fb);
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
  const BondFace f = bond_face(a, face_with_normal(a, Vec3::UnitX()), b, face_with_normal(b, -Vec3::UnitX()));
  ASSERT_EQ(f.points.npoints, 4);
  for (int k = 0; k < 4; k++) {
    EXPECT_NEAR((f.opening[k] - shift).norm(), 0.0, 1e-14);
    EXPECT_NEAR(f.points.points[k].gap, shift.x(), 1e-14);
    // the point midway between the two corners
    EXPECT_NEAR(f.points.points[k].x.x(), 1.0 + 0.5 * shift.x(), 1e-14);
  }
}
