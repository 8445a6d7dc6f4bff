// Voronoi cells of a convex grain: the cells tile the grain, are valid convex polyhedra, obey
// the Voronoi property, and two neighbours see the same shared face bit for bit.
#include "core/grain_shape.h"
#include "core/mass_properties.h"
#include "core/polyhedron_check.h"
#include "core/primitives.h"
#include "core/voronoi_cells.h"

#include <gtest/gtest.h>

using namespace bcm;

namespace {
std::vector<Vec3> seeds_inside(const Polyhedron &p, int n, Rng &rng)
{
  std::vector<Vec3> s;
  for (int k = 0; k < n; ++k) s.push_back(random_point_inside(p, rng));
  return s;
}
}    // namespace

TEST(VoronoiCells, TwoSeedsCutABoxInHalves)
{
  const Polyhedron box = make_box(2.0, 1.0, 1.0);
  const Tessellation t = voronoi_cells(box, {Vec3(-0.7, 0.1, 0.0), Vec3(0.3, 0.1, 0.0)});
  ASSERT_EQ(t.error, "");
  ASSERT_EQ(t.cells.size(), 2u);
  // bisector plane x = -0.2: volumes 0.8 and 1.2
  EXPECT_NEAR(mass_properties(t.cells[0].shape).volume, 0.8, 1e-14);
  EXPECT_NEAR(mass_properties(t.cells[1].shape).volume, 1.2, 1e-14);
  EXPECT_EQ(t.cells[0].shape.faces.size(), 6u);
  const auto sf = shared_faces(t);
  ASSERT_EQ(sf.size(), 1u);
  EXPECT_NEAR(face_area(t.cells[0].shape, sf[0].fa), 1.0, 1e-14);
  for (int v : t.cells[0].shape.faces[sf[0].fa]) EXPECT_NEAR(t.cells[0].shape.vertices[v].x(), -0.2, 1e-15);
  EXPECT_EQ(t.cells[0].neighbor[sf[0].fa], 1);
}

TEST(VoronoiCells, OneSeedIsTheGrain)
{
  const Polyhedron oct = make_octahedron(1.0);
  const Tessellation t = voronoi_cells(oct, {Vec3(0.1, 0.0, 0.0)});
  ASSERT_EQ(t.error, "");
  ASSERT_EQ(t.cells.size(), 1u);
  EXPECT_NEAR(mass_properties(t.cells[0].shape).volume, mass_properties(oct).volume, 1e-15);
  for (int n : t.cells[0].neighbor) EXPECT_EQ(n, -1);
}

TEST(VoronoiCells, RandomGrainsTileExactlyWithIdenticalSharedFaces)
{
  Rng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const Polyhedron grain = random_sphere_hull(40, 1.0e-3, rng);    // d = 1 mm: absolute tolerances scale
    const int n = 2 + trial % 19;
    const std::vector<Vec3> seeds = seeds_inside(grain, n, rng);
    const Tessellation t = voronoi_cells(grain, seeds);
    ASSERT_EQ(t.error, "") << "trial " << trial;
    ASSERT_EQ(int(t.cells.size()), n);
    const double vgrain = mass_properties(grain).volume;
    double vsum = 0.0;
    for (int k = 0; k < n; ++k) {
      const Polyhedron &c = t.cells[k].shape;
      ASSERT_EQ(check_polyhedron(c, 1e-9), "") << "trial " << trial << " cell " << k;
      vsum += mass_properties(c).volume;
      // closed surface: sum of area vectors vanishes
      Vec3 a = Vec3::Zero();
      for (int f = 0; f < int(c.faces.size()); ++f) a += face_area_vector(c, f);
      EXPECT_LT(a.norm(), 1e-12 * 1e-6);
      // Voronoi property: each vertex is no closer to another seed than to its own
      for (const Vec3 &v : c.vertices)
        for (int m = 0; m < n; ++m)
          EXPECT_GE((v - seeds[m]).norm(), (v - seeds[k]).norm() - 1e-12 * 1e-3);
      // a vertex is inside the grain
      for (const Vec3 &v : c.vertices) EXPECT_TRUE(contains(grain, v, 1e-12 * 1e-3));
    }
    EXPECT_NEAR(vsum / vgrain, 1.0, 1e-12) << "trial " << trial;

    for (const SharedFace &s : shared_faces(t)) {
      const Polyhedron &pa = t.cells[s.a].shape, &pb = t.cells[s.b].shape;
      const auto &fa = pa.faces[s.fa], &fb = pb.faces[s.fb];
      ASSERT_EQ(fa.size(), fb.size());
      // same points, bit for bit, in opposite cyclic order
      const std::size_t m = fa.size();
      std::size_t off = 0;
      while (off < m && pb.vertices[fb[off]] != pa.vertices[fa[0]]) ++off;
      ASSERT_LT(off, m);
      for (std::size_t k = 0; k < m; ++k)
        EXPECT_EQ(pa.vertices[fa[k]], pb.vertices[fb[(off + m - k) % m]]);
      const Vec3 na = face_area_vector(pa, s.fa), nb = face_area_vector(pb, s.fb);
      EXPECT_NEAR((na + nb).norm(), 0.0, 1e-12 * na.norm());
      EXPECT_NEAR(face_area(pa, s.fa), face_area(pb, s.fb), 1e-14 * face_area(pa, s.fa));
      // on the bisector, with normal along s_b - s_a
      EXPECT_NEAR(na.normalized().dot((seeds[s.b] - seeds[s.a]).normalized()), 1.0, 1e-12);
      EXPECT_EQ(t.cells[s.b].neighbor[s.fb], s.a);
    }
  }
}

TEST(VoronoiCells, DegenerateSeedsAreRefusedNotPassedOn)
{
  // the 8 octant centres of a cube: 8 seeds equidistant from the cube's centre
  const Polyhedron cube = make_box(2.0, 2.0, 2.0);
  std::vector<Vec3> seeds;
  for (int a : {-1, 1})
    for (int b : {-1, 1})
      for (int c : {-1, 1}) seeds.emplace_back(0.5 * a, 0.5 * b, 0.5 * c);
  const Tessellation t = voronoi_cells(cube, seeds);
  EXPECT_NE(t.error, "");
  EXPECT_TRUE(t.cells.empty());
}

TEST(VoronoiCells, SeedOutsideTheGrainIsAnError)
{
  const Polyhedron cube = make_box(1.0, 1.0, 1.0);
  const Tessellation t = voronoi_cells(cube, {Vec3(0.0, 0.0, 0.0), Vec3(5.0, 0.0, 0.0), Vec3(0.1, 0.3, 0.0)});
  EXPECT_NE(t.error, "");
}
