// cut_grain: exactly n_cl cells without slivers, reproducible from the seed, and cells whose
// volume spread grows with the disorder lambda.
#include "core/grain_cutter.h"
#include "core/grain_shape.h"
#include "core/mass_properties.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace bcm;

namespace {
// coefficient of variation of the cell volumes over `grains` grains
double volume_cv(double lambda, int grains, std::uint64_t seed)
{
  CutOptions o;
  o.cells = 10;
  o.disorder = lambda;
  double s1 = 0.0, s2 = 0.0;
  int n = 0;
  for (int g = 0; g < grains; ++g) {
    Rng rng = stream(seed, g);
    const Polyhedron grain = random_sphere_hull(40, 1.0, rng);
    const CutGrain c = cut_grain(grain, o, rng);
    EXPECT_EQ(c.cells.error, "");
    const double vg = mass_properties(grain).volume;
    for (const auto &cell : c.cells.cells) {
      const double v = mass_properties(cell.shape).volume / (vg / 10.0);
      s1 += v, s2 += v * v, ++n;
    }
  }
  const double mean = s1 / n;
  return std::sqrt(s2 / n - mean * mean) / mean;
}
}    // namespace

TEST(GrainCutter, ExactCellCountNoSlivers)
{
  for (int ncl : {1, 2, 3, 5, 10, 20, 40})
    for (double lambda : {0.0, 0.25, 1.0}) {
      Rng rng = stream(7, ncl);
      const Polyhedron grain = random_sphere_hull(40, 2.0, rng);
      CutOptions o;
      o.cells = ncl;
      o.disorder = lambda;
      const CutGrain c = cut_grain(grain, o, rng);
      ASSERT_EQ(c.cells.error, "") << ncl << " " << lambda;
      ASSERT_EQ(int(c.cells.cells.size()), ncl);
      EXPECT_EQ(sliver(c.cells, mass_properties(grain).volume, o), "");
      const double vg = mass_properties(grain).volume;
      const double ell = std::cbrt(vg / ncl);
      double vsum = 0.0;
      for (const auto &cell : c.cells.cells) {
        const double v = mass_properties(cell.shape).volume;
        vsum += v;
        EXPECT_GE(v, 1e-3 * vg);
        for (int f = 0; f < int(cell.shape.faces.size()); ++f) EXPECT_GE(face_area(cell.shape, f), 1e-6 * ell * ell);
      }
      EXPECT_NEAR(vsum / vg, 1.0, 1e-12);
    }
}

TEST(GrainCutter, SameSeedSameCells)
{
  CutOptions o;
  Rng r1 = stream(99, 3), r2 = stream(99, 3), r3 = stream(99, 4);
  const Polyhedron g1 = random_sphere_hull(40, 1.0, r1), g2 = random_sphere_hull(40, 1.0, r2);
  const CutGrain a = cut_grain(g1, o, r1), b = cut_grain(g2, o, r2);
  ASSERT_EQ(a.cells.cells.size(), b.cells.cells.size());
  for (std::size_t k = 0; k < a.cells.cells.size(); ++k) {
    EXPECT_EQ(a.cells.cells[k].shape.vertices, b.cells.cells[k].shape.vertices);
    EXPECT_EQ(a.cells.cells[k].shape.faces, b.cells.cells[k].shape.faces);
  }
  const Polyhedron g3 = random_sphere_hull(40, 1.0, r3);
  EXPECT_NE(g1.vertices, g3.vertices);
}

TEST(GrainCutter, VolumeSpreadGrowsWithDisorder)
{
  const double cv0 = volume_cv(0.0, 30, 11), cv25 = volume_cv(0.25, 30, 11), cv50 = volume_cv(0.5, 30, 11),
               cv100 = volume_cv(1.0, 30, 11);
  std::printf("[ cv ] cell-volume CV over 30 grains x 10 cells: lambda 0: %.3f, 0.25: %.3f, 0.5: %.3f, 1: %.3f\n",
              cv0, cv25, cv50, cv100);
  EXPECT_LT(cv0, 0.15);    // CVT: nearly equal volumes
  EXPECT_LT(cv0, cv25);
  EXPECT_LT(cv25, cv50);
  EXPECT_LT(cv50, cv100);
}
