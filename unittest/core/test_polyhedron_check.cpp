// Every kind of bad shape is caught, with a message saying what is wrong.
#include "core/polyhedron_check.h"
#include "core/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace bcm;

namespace {
bool says(const std::string &msg, const std::string &part) { return msg.find(part) != std::string::npos; }
}    // namespace

TEST(PolyhedronCheck, ValidShapesPass)
{
  EXPECT_EQ(check_polyhedron(make_box(1, 2, 3)), "");
  EXPECT_EQ(check_polyhedron(make_regular_tetrahedron(1)), "");
  EXPECT_EQ(check_polyhedron(make_octahedron(1)), "");
}

TEST(PolyhedronCheck, FaceWithTwoVertices)
{
  Polyhedron p = make_box(1, 1, 1);
  p.faces[2] = {0, 1};
  EXPECT_TRUE(says(check_polyhedron(p), "face 3 has fewer than 3 vertices"));
}

TEST(PolyhedronCheck, NotClosed)
{
  Polyhedron p = make_box(1, 1, 1);
  p.faces.pop_back();
  p.faces.push_back({0, 1, 2});    // keeps 6 faces but leaves holes
  p.faces.pop_back();
  EXPECT_TRUE(says(check_polyhedron(p), "not closed"));
}

TEST(PolyhedronCheck, InwardNormals)
{
  Polyhedron p = make_box(1, 1, 1);
  for (auto &f : p.faces) std::reverse(f.begin(), f.end());
  EXPECT_TRUE(says(check_polyhedron(p), "point inward"));
}

TEST(PolyhedronCheck, InconsistentOrientation)
{
  Polyhedron p = make_box(1, 1, 1);
  std::reverse(p.faces[0].begin(), p.faces[0].end());
  EXPECT_TRUE(says(check_polyhedron(p), "consistently oriented"));
}

TEST(PolyhedronCheck, NonPlanarFace)
{
  Polyhedron p = make_box(1, 1, 1);
  p.vertices[7].z() += 0.01;    // a corner lifted off three face planes
  EXPECT_TRUE(says(check_polyhedron(p), "is not planar"));
}

TEST(PolyhedronCheck, PlanarWithinTolerance)
{
  Polyhedron p = make_box(1, 1, 1);
  p.vertices[7].z() += 1e-9;
  EXPECT_EQ(check_polyhedron(p, 1e-6), "");
  EXPECT_TRUE(says(check_polyhedron(p, 1e-12), "is not planar"));
}

TEST(PolyhedronCheck, NonConvex)
{
  // octahedron with its top vertex pushed down into the body: closed, planar, not convex
  Polyhedron p = make_octahedron(1);
  p.vertices[4].z() = -0.5;
  EXPECT_TRUE(says(check_polyhedron(p), "not convex"));
}

TEST(PolyhedronCheck, ZeroVolume)
{
  // tetrahedron flattened into a plane
  Polyhedron p = make_regular_tetrahedron(1);
  for (auto &v : p.vertices) v.z() = 0.0;
  const std::string msg = check_polyhedron(p);
  EXPECT_TRUE(says(msg, "volume is zero") || says(msg, "zero area")) << msg;
}

TEST(PolyhedronCheck, TooFewVertices)
{
  Polyhedron p;
  p.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  p.faces = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_TRUE(says(check_polyhedron(p), "at least 4"));
}

TEST(PolyhedronCheck, VertexOutOfRange)
{
  Polyhedron p = make_box(1, 1, 1);
  p.faces[1][0] = 8;
  EXPECT_TRUE(says(check_polyhedron(p), "refers to vertex 9"));
}

// a vertex inserted on an edge at the place of one of its ends: closed and oriented, but one
// edge has zero length
TEST(PolyhedronCheck, ZeroLengthEdge)
{
  Polyhedron p = make_box(1, 1, 1);
  const int a = p.faces[0][0], b = p.faces[0][1];
  p.vertices.push_back(p.vertices[a]);
  const int dup = int(p.vertices.size()) - 1;
  for (auto &f : p.faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int u = f[k], v = f[(k + 1) % f.size()];
      if ((u == a && v == b) || (u == b && v == a)) {
        f.insert(f.begin() + long(k) + 1, dup);
        break;
      }
    }
  EXPECT_TRUE(says(check_polyhedron(p), "has zero length")) << check_polyhedron(p);
}

TEST(PolyhedronCheck, NonFiniteAndOutOfScaleCoordinates)
{
  for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    Polyhedron p = make_box(1, 1, 1);
    p.vertices[3].y() = bad;
    EXPECT_TRUE(says(check_polyhedron(p), "vertex 4 has a coordinate that is not a finite number"));
  }
  Polyhedron big = make_box(1e120, 1e120, 1e120);
  EXPECT_TRUE(says(check_polyhedron(big), "beyond")) << check_polyhedron(big);
  Polyhedron tiny = make_box(1e-110, 1e-110, 1e-110);
  EXPECT_TRUE(says(check_polyhedron(tiny), "is below")) << check_polyhedron(tiny);
  // the largest and smallest sizes handled still pass
  EXPECT_EQ(check_polyhedron(make_box(1e79, 1e79, 1e79)), "");
  EXPECT_EQ(check_polyhedron(make_box(1e-79, 1e-79, 1e-79)), "");
}
