// Convex hulls: exact shapes come out with merged polygonal faces; random hulls are valid
// convex polyhedra whose volume agrees between the divergence theorem and the tetrahedra, and
// whose inertia tensor rotates as R I R^T.
#include "core/convex_hull.h"
#include "core/mass_properties.h"
#include "core/polyhedron_check.h"
#include "core/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

using namespace bcm;

namespace {
std::vector<Vec3> random_on_sphere(int n, double r, std::mt19937_64 &rng)
{
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.push_back(r * Vec3(g(rng), g(rng), g(rng)).normalized());
  return pts;
}

// V = 1/3 sum_f (c_f . n_f) A_f (divergence theorem with the field x)
double divergence_volume(const Polyhedron &p)
{
  double v = 0.0;
  for (int f = 0; f < int(p.faces.size()); ++f) v += face_center(p, f).dot(face_area_vector(p, f)) / 3.0;
  return v;
}
}    // namespace

TEST(ConvexHull, CubeCornersAndInteriorPoints)
{
  std::vector<Vec3> pts = make_box(2, 2, 2).vertices;
  pts.emplace_back(0.1, 0.2, -0.3);    // interior
  pts.emplace_back(1.0, 0.0, 0.0);     // centre of a face
  pts.emplace_back(1.0, 1.0, 0.0);     // middle of an edge
  const Polyhedron h = convex_hull(pts);
  EXPECT_EQ(h.vertices.size(), 8u);
  EXPECT_EQ(h.faces.size(), 6u);
  for (const auto &f : h.faces) EXPECT_EQ(f.size(), 4u);
  EXPECT_EQ(check_polyhedron(h), "");
  EXPECT_NEAR(mass_properties(h).volume, 8.0, 1e-12);
}

TEST(ConvexHull, NonExtremePointsFirst)
{
  // the first points (which seed the construction) lie on a face, on an edge and inside
  std::vector<Vec3> pts = {Vec3(0.0, 0.0, 1.0), Vec3(1.0, 1.0, 0.0), Vec3(0.1, -0.2, 0.3), Vec3(0.0, 1.0, 0.2)};
  for (const Vec3 &v : make_box(2, 2, 2).vertices) pts.push_back(v);
  const Polyhedron h = convex_hull(pts);
  EXPECT_EQ(h.vertices.size(), 8u);
  EXPECT_EQ(h.faces.size(), 6u);
  EXPECT_EQ(check_polyhedron(h), "");
  EXPECT_NEAR(mass_properties(h).volume, 8.0, 1e-12);
}

TEST(ConvexHull, OctahedronFromItsVertices)
{
  const Polyhedron h = convex_hull(make_octahedron(1.0).vertices);
  EXPECT_EQ(h.faces.size(), 8u);
  EXPECT_EQ(check_polyhedron(h), "");
  EXPECT_NEAR(mass_properties(h).volume, 4.0 / 3.0, 1e-12);
}

TEST(ConvexHull, CoplanarPointsThrow)
{
  std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(0.5, 0.2, 0)};
  EXPECT_THROW(convex_hull(pts), std::invalid_argument);
  EXPECT_THROW(convex_hull({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}), std::invalid_argument);
}

TEST(ConvexHull, RandomHullsProperties)
{
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 4 + trial * 2;
    const Polyhedron h = convex_hull(random_on_sphere(n, 0.5, rng));
    ASSERT_EQ(check_polyhedron(h), "") << "trial " << trial;
    EXPECT_EQ(int(h.vertices.size()), n);    // points on a sphere are all extreme

    const MassProperties mp = mass_properties(h);
    EXPECT_GT(mp.volume, 0.0);
    EXPECT_LT(mp.volume, 4.0 / 3.0 * M_PI * 0.125);
    EXPECT_NEAR(divergence_volume(h), mp.volume, 1e-13);

    // Euler's formula V - E + F = 2
    std::size_t nedge2 = 0;
    for (const auto &f : h.faces) nedge2 += f.size();
    EXPECT_EQ(int(h.vertices.size()) - int(nedge2 / 2) + int(h.faces.size()), 2);

    // inertia invariance under rotation
    const Quat q = Quat::UnitRandom();
    const Mat3 r = q.toRotationMatrix();
    const MassProperties mr = mass_properties(transformed(h, q, Vec3(1, 2, 3)));
    EXPECT_NEAR((mr.inertia - r * mp.inertia * r.transpose()).norm(), 0.0, 1e-13);
    EXPECT_NEAR((mr.centroid - (r * mp.centroid + Vec3(1, 2, 3))).norm(), 0.0, 1e-13);

    // the support function bounds every vertex and is attained by one
    const Vec3 d = Vec3::Random().normalized();
    const double s = support(h, d);
    for (const Vec3 &v : h.vertices) EXPECT_LE(d.dot(v), s);
    EXPECT_DOUBLE_EQ(d.dot(h.vertices[support_vertex(h, d)]), s);
  }
}

TEST(ConvexHull, CanonicalOrder)
{
  // same input, same output on every rank and every call: vertices in input order, each face
  // starting at its lowest vertex, faces sorted
  std::mt19937_64 rng(7);
  const std::vector<Vec3> pts = random_on_sphere(30, 1.0, rng);
  const Polyhedron a = convex_hull(pts), b = convex_hull(pts);
  ASSERT_EQ(a.vertices.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(a.vertices[i], pts[i]);
  EXPECT_EQ(a.faces, b.faces);
  for (std::size_t f = 0; f < a.faces.size(); ++f) {
    EXPECT_EQ(a.faces[f][0], *std::min_element(a.faces[f].begin(), a.faces[f].end()));
    if (f) EXPECT_LT(a.faces[f - 1], a.faces[f]);
  }
}
