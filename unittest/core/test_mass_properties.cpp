// Mass properties of exact polyhedra against their analytic values, and of rotated and
// translated copies (volume, centroid and principal moments are invariant; I -> R I R^T).
#include "core/mass_properties.h"
#include "core/polyhedron_check.h"
#include "core/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace bcm;

namespace {
constexpr double TOL = 1e-12;

void expect_mat_near(const Mat3 &a, const Mat3 &b, double tol)
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), tol) << "entry " << i << "," << j;
}

// rotation and translation applied to the analytic case
const Quat ROT = Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, -2.0, 0.5).normalized()));
const Vec3 SHIFT(3.0, -1.5, 12.25);

void expect_rigid_copy(const Polyhedron &p)
{
  const MassProperties a = mass_properties(p);
  const MassProperties b = mass_properties(transformed(p, ROT, SHIFT));
  const Mat3 r = ROT.toRotationMatrix();
  const double scale = a.inertia.norm();
  EXPECT_NEAR(b.volume, a.volume, TOL * a.volume);
  EXPECT_NEAR((b.centroid - (r * a.centroid + SHIFT)).norm(), 0.0, 1e-12 * SHIFT.norm());
  expect_mat_near(b.inertia, r * a.inertia * r.transpose(), 1e-11 * scale);
}
}    // namespace

TEST(MassProperties, UnitCube)
{
  const Polyhedron p = make_box(1, 1, 1);
  ASSERT_EQ(check_polyhedron(p), "");
  const MassProperties mp = mass_properties(p);
  EXPECT_NEAR(mp.volume, 1.0, TOL);
  EXPECT_NEAR(mp.centroid.norm(), 0.0, TOL);
  expect_mat_near(mp.inertia, Mat3::Identity() / 6.0, TOL);    // m (a^2 + a^2) / 12
  expect_rigid_copy(p);
}

TEST(MassProperties, Box)
{
  const double a = 1.0, b = 2.0, c = 3.0;
  const Polyhedron p = make_box(a, b, c);
  ASSERT_EQ(check_polyhedron(p), "");
  const MassProperties mp = mass_properties(p);
  const double m = a * b * c;
  EXPECT_NEAR(mp.volume, m, TOL * m);
  Mat3 expect = Mat3::Zero();
  expect(0, 0) = m * (b * b + c * c) / 12.0;
  expect(1, 1) = m * (a * a + c * c) / 12.0;
  expect(2, 2) = m * (a * a + b * b) / 12.0;
  expect_mat_near(mp.inertia, expect, TOL * m * c * c);
  expect_rigid_copy(p);
}

TEST(MassProperties, RegularTetrahedron)
{
  const double a = 2.0;
  const Polyhedron p = make_regular_tetrahedron(a);
  ASSERT_EQ(check_polyhedron(p), "");
  const MassProperties mp = mass_properties(p);
  const double v = a * a * a / (6.0 * std::sqrt(2.0));
  EXPECT_NEAR(mp.volume, v, TOL * v);
  EXPECT_NEAR(mp.centroid.norm(), 0.0, TOL);
  expect_mat_near(mp.inertia, Mat3::Identity() * v * a * a / 20.0, TOL * v * a * a);    // isotropic, m a^2/20
  expect_rigid_copy(p);
}

TEST(MassProperties, Octahedron)
{
  const double r = 1.5;
  const Polyhedron p = make_octahedron(r);
  ASSERT_EQ(check_polyhedron(p), "");
  const MassProperties mp = mass_properties(p);
  const double v = 4.0 / 3.0 * r * r * r;
  EXPECT_NEAR(mp.volume, v, TOL * v);
  expect_mat_near(mp.inertia, Mat3::Identity() * v * r * r / 5.0, TOL * v * r * r);    // m r^2 / 5
  expect_rigid_copy(p);
}

TEST(PrincipalAxes, RecoversRotationOfBox)
{
  const Polyhedron p = transformed(make_box(1.0, 2.0, 3.0), ROT, SHIFT);
  const MassProperties mp = mass_properties(p);
  const PrincipalAxes pa = principal_axes(mp.inertia);
  const double m = 6.0;
  EXPECT_NEAR(pa.moments[0], m * (1 + 4) / 12.0, 1e-12 * m);     // smallest: about the long axis (z)
  EXPECT_NEAR(pa.moments[1], m * (1 + 9) / 12.0, 1e-12 * m);
  EXPECT_NEAR(pa.moments[2], m * (4 + 9) / 12.0, 1e-12 * m);
  // body-frame inertia is diagonal, and R diag R^T gives back the lab tensor
  const Mat3 r = pa.rotation.toRotationMatrix();
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  expect_mat_near(r * pa.moments.asDiagonal() * r.transpose(), mp.inertia, 1e-12 * m);
  // the sign rule makes the frame a function of the tensor alone: a tensor that differs by
  // round-off (as after a write_data/read_data round trip) gives the same rotation
  Mat3 noisy = mp.inertia;
  noisy(0, 1) += 1e-15 * m;
  noisy(1, 0) += 1e-15 * m;
  const PrincipalAxes pb = principal_axes(noisy);
  EXPECT_NEAR((pb.rotation.toRotationMatrix() - r).norm(), 0.0, 1e-12);
}
