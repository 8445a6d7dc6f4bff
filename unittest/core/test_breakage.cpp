// Fragments and the breakage index: fragments are the components the links make, B_r is 0 for
// intact grains, grows as grains split, is 1 for a distribution equal to h* and has the value
// the log-area formula gives when every grain is crushed into its cells.
#include "core/breakage.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace bcm;

TEST(Breakage, EquivalentDiameterIsTheSphereOfTheVolume)
{
  EXPECT_NEAR(equivalent_diameter(M_PI / 6.0 * 8.0), 2.0, 1e-14);
}

TEST(Breakage, FragmentsAreTheComponentsOfTheLinks)
{
  std::vector<int> f;
  // 0-1-2 and 3-4 joined, 5 alone
  EXPECT_EQ(label_fragments(6, {{0, 1}, {2, 1}, {4, 3}}, f), 3);
  EXPECT_EQ(f, (std::vector<int>{0, 0, 0, 1, 1, 2}));
  EXPECT_EQ(label_fragments(4, {}, f), 4);
  EXPECT_EQ(label_fragments(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}, f), 1);
}

TEST(Breakage, IsZeroForIntactGrainsAndGrowsAsTheySplit)
{
  // 20 grains of diameters 0.8 .. 1.2, each of 10 equal cells
  std::vector<std::pair<double, double>> grains;
  for (int g = 0; g < 20; g++) {
    const double d = 0.8 + 0.4 * g / 19.0;
    grains.push_back({d, M_PI / 6.0 * d * d * d});
  }
  const double d_max = 1.2, d_min = equivalent_diameter(M_PI / 6.0 * 0.512 / 10.0), alpha = 2.6;
  EXPECT_EQ(breakage_index(grains, grains, d_min, d_max, alpha), 0.0);
  double last = 0.0;
  std::vector<std::pair<double, double>> fragments = grains;
  for (int g = 0; g < 20; g++) {
    // grain g falls apart into its cells
    const double v = fragments[g].second / 10.0;
    fragments[g] = {equivalent_diameter(v), v};
    for (int c = 1; c < 10; c++) fragments.push_back({equivalent_diameter(v), v});
    const double b = breakage_index(fragments, grains, d_min, d_max, alpha);
    EXPECT_GT(b, last) << "grain " << g;
    last = b;
  }
}

TEST(Breakage, IsOneForTheUltimateDistribution)
{
  // equal grains of d_max; fragments that sample h* = (d / d_max)^0.4 on a fine log grid
  const double d_max = 1.0, d_min = 0.01, alpha = 2.6;
  const std::vector<std::pair<double, double>> grains(5, {d_max, 1.0});
  std::vector<std::pair<double, double>> fragments;
  const int n = 20000;
  double below = 0.0;
  for (int k = 0; k <= n; k++) {
    const double d = d_min * std::pow(d_max / d_min, double(k) / n);
    const double h = std::pow(d / d_max, 3.0 - alpha);
    fragments.push_back({d, h - below});
    below = h;
  }
  EXPECT_NEAR(breakage_index(fragments, grains, d_min, d_max, alpha), 1.0, 1e-3);
}

TEST(Breakage, EveryGrainInItsCellsGivesTheLogAreaRatio)
{
  // equal grains of d_0 = 1 in 10 equal cells, all of them apart, d_min the cell: B_r is
  // ln(10^(1/3)) / ((1 - 10^(-0.4/3)) / 0.4) = 1.161, above 1 (the convention of d_min matters)
  const double d0 = 1.0, alpha = 2.6, d_cell = d0 * std::cbrt(0.1);
  const std::vector<std::pair<double, double>> grains(10, {d0, 1.0});
  const std::vector<std::pair<double, double>> cells(100, {d_cell, 0.1});
  const double expect = std::log(10.0) / 3.0 / ((1.0 - std::pow(0.1, 0.4 / 3.0)) / 0.4);
  EXPECT_NEAR(breakage_index(cells, grains, d_cell, d0, alpha), expect, 1e-12);
  EXPECT_NEAR(expect, 1.161, 1e-3);
}
