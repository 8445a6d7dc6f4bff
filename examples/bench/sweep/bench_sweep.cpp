// Benchmark of the core's Gauss-Seidel sweep alone, without LAMMPS: how the cost of a point's
// update grows with the sample when the grains' K^-1 leave the caches (doc/Howto_bcm.rst,
// "What a step costs").
//
// L^3 grains on a cubic lattice, each of 10 cells glued by elastic bond points (so that each
// grain is one block with a 60 x 60 K^-1, as an intact grain of the paper's), and 5 Coulomb
// points on each face between two neighbouring grains, between cells drawn at random. Every
// point is pushed closed (a negative shift), so that every update moves its grains. Prints,
// for each L, per swept (Coulomb) point and sweep: the sweep in forward order (sorted by its
// bodies), in one random order, in one random order of tiles of 2 x 2 x 2 grains, each tile's
// points together (order random/tile), and, as a reference that keeps the K^-1 it reads in the
// caches, in forward order with every point moved onto the same two grains (the same
// arithmetic on two K^-1); each with K^-1 read in double, then in float (core/body_blocks.h).
//   bcm_bench_sweep [L ...]     (default 5 10 16: 1,250, 10,000 and 40,960 cells)
#include "core/body_blocks.h"
#include "core/delassus.h"
#include "core/nlgs.h"
#include "core/random.h"
#include "core/sweep_sequence.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

constexpr int CELLS = 10;

struct Sample {
  std::vector<bcm::SolverBody> bodies;
  std::vector<bcm::SolverContact> points;
  std::vector<int> swept;    // the Coulomb points, sorted by (a, b)
};

bcm::SolverBody cell()
{
  bcm::SolverBody s;
  const double m = 3e-7, inertia = 6e-15;    // a 0.5 mm cell of density 2650
  s.inv_mass = bcm::Mat3::Identity() / m;
  s.inv_inertia = bcm::Mat3::Identity() / inertia;
  return s;
}

bcm::SolverContact joining(int a, int b, const bcm::Vec3 &n, bcm::Rng &rng)
{
  bcm::SolverContact c;
  c.a = a, c.b = b, c.frame = bcm::contact_frame(n);
  c.ra = 2e-4 * bcm::unit_vector(rng), c.rb = 2e-4 * bcm::unit_vector(rng);
  return c;
}

// the sample of L^3 grains
Sample build(int L, bcm::Rng &rng)
{
  Sample s;
  const int ngrains = L * L * L;
  s.bodies.assign(std::size_t(ngrains) * CELLS, cell());
  for (int g = 0; g < ngrains; g++)
    for (int i = 0; i < CELLS; i++)
      for (int j = i + 1; j < std::min(CELLS, i + 4); j++)    // 24 glued pairs a grain
        for (int k = 0; k < 4; k++) {
          bcm::SolverContact c = joining(g * CELLS + i, g * CELLS + j, bcm::unit_vector(rng), rng);
          c.law = bcm::SolverContact::ELASTIC;
          c.compliance = bcm::Vec3::Constant(1e-4);
          s.points.push_back(c);
        }
  const bcm::Vec3 axis[3] = {bcm::Vec3::UnitX(), bcm::Vec3::UnitY(), bcm::Vec3::UnitZ()};
  for (int x = 0; x < L; x++)
    for (int y = 0; y < L; y++)
      for (int z = 0; z < L; z++) {
        const int g = (x * L + y) * L + z;
        const int next[3] = {x + 1 < L ? g + L * L : -1, y + 1 < L ? g + L : -1, z + 1 < L ? g + 1 : -1};
        for (int d = 0; d < 3; d++)
          for (int k = 0; next[d] >= 0 && k < 5; k++) {
            const int a = g * CELLS + int(bcm::uniform01(rng) * CELLS);
            const int b = next[d] * CELLS + int(bcm::uniform01(rng) * CELLS);
            bcm::SolverContact c = joining(a, b, axis[d], rng);
            c.mu = 0.4, c.shift = -1e-3;
            s.points.push_back(c);
          }
      }
  for (int k = 0; k < int(s.points.size()); k++)
    if (s.points[k].law == bcm::SolverContact::COULOMB) s.swept.push_back(k);
  std::sort(s.swept.begin(), s.swept.end(), [&](int i, int j) {
    return std::make_pair(s.points[i].a, s.points[i].b) < std::make_pair(s.points[j].a, s.points[j].b);
  });
  return s;
}

// ns per swept point per sweep, over sweeps that take at least half a second
double time_sweeps(Sample &s, const std::vector<int> &order, const bcm::BodyBlocks &blocks)
{
  int sweeps = 0;
  double elapsed = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  while (elapsed < 0.5) {
    bcm::sweep(s.points, order, s.bodies, 1.0, &blocks, false);
    sweeps++;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return 1e9 * elapsed / (double(sweeps) * double(order.size()));
}

}    // namespace

int main(int argc, char **argv)
{
  std::vector<int> sizes;
  for (int k = 1; k < argc; k++) sizes.push_back(std::atoi(argv[k]));
  if (sizes.empty()) sizes = {5, 10, 16};
  std::printf("%8s %8s %10s %8s %10s %10s %10s %10s\n", "grains", "cells", "swept pts", "K^-1", "MB", "forward", "random",
              "random");
  std::printf("%8s %8s %10s %8s %10s %10s %10s %10s\n", "", "", "", "", "", "(one K^-1)", "", "in tiles");
  for (int L : sizes) {
    if (L < 1) {
      std::fprintf(stderr, "bcm_bench_sweep: L must be a positive integer, got %d\n", L);
      return 1;
    }
    // the two ways of keeping K^-1 in turn, on the same sample and the same orders
    for (const auto storage : {bcm::BodyBlocks::Storage::in_double, bcm::BodyBlocks::Storage::in_float}) {
      bcm::Rng rng = bcm::stream(2017, std::uint64_t(L));
      Sample s = build(L, rng);
      bcm::BodyBlocks blocks;
      blocks.build(s.points, s.bodies, storage);
      bcm::prepare_points(s.points, s.bodies, &blocks);
      std::vector<int> shuffled = s.swept;
      bcm::shuffle(shuffled.data(), int(shuffled.size()), rng);
      const double forward = time_sweeps(s, s.swept, blocks);
      const double random = time_sweeps(s, shuffled, blocks);
      // random in tiles of 2 x 2 x 2 grains (order random/tile), by the grain of a point's body a
      std::vector<int> tile(s.points.size(), 0);
      const int nt = (L + 1) / 2;
      for (int k : s.swept) {
        const int g = s.points[k].a / CELLS, x = g / (L * L), y = (g / L) % L, z = g % L;
        tile[k] = ((x / 2) * nt + y / 2) * nt + z / 2;
      }
      bcm::SweepSequence tiles(bcm::SweepOrder::random_tiles, s.swept, s.points, &tile);
      const double tiled = time_sweeps(s, tiles.next(0, rng), blocks);
      // the reference: every point moved onto grain 0's and grain 1's cells (the same cells
      // within the grain, the same lever arms), so that all the sweeps read two grains' K^-1
      Sample one = s;
      for (int k : one.swept) {
        bcm::SolverContact &c = one.points[k];
        c.a = c.a % CELLS, c.b = CELLS + c.b % CELLS;
      }
      bcm::prepare_points(one.points, one.bodies, &blocks);
      const double cached = time_sweeps(one, one.swept, blocks);
      const int ngrains = L * L * L;
      std::printf("%8d %8d %10zu %8s %10.1f %10.1f %10.1f %10.1f\n", ngrains, ngrains * CELLS, s.swept.size(),
                  storage == bcm::BodyBlocks::Storage::in_double ? "double" : "float", blocks.memory_bytes() / 1e6, forward,
                  random, tiled);
      std::printf("%8s %8s %10s %8s %10s %10.1f %10s\n", "", "", "", "", "", cached, "");
    }
  }
  std::printf("ns per swept point per sweep, K^-1 read in double or in float (core/body_blocks.h);\n"
              "(one K^-1): forward order with every point on the same two grains;\n"
              "in tiles: random order of tiles of 2 x 2 x 2 grains, each tile's points together in random order\n");
  return 0;
}
