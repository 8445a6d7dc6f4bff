// The order of each sweep's points: forward and alternate are fixed, random orders visit every
// point once per sweep in an order drawn anew, random_cells keeps each first body's points
// together in their order, random_tiles keeps each tile's points together in an order of their own.
#include "core/sweep_sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

using namespace bcm;

namespace {

// 60 points, point k between bodies k / 6 and k / 6 + 1, in tile k % 5 (not the order of the points)
struct Points {
  std::vector<SolverContact> contacts;
  std::vector<int> forward, tile;
  Points()
  {
    for (int k = 0; k < 60; k++) {
      SolverContact c;
      c.a = k / 6, c.b = k / 6 + 1;
      contacts.push_back(c);
      forward.push_back(k);
      tile.push_back(k % 5);
    }
  }
};

bool is_permutation_of(const std::vector<int> &order, const std::vector<int> &points)
{
  return std::is_permutation(order.begin(), order.end(), points.begin(), points.end());
}

// the runs of consecutive equal keys of `order`, each key once: true if every key's points are together
template <class Key> bool together(const std::vector<int> &order, Key key)
{
  std::set<int> done;
  for (std::size_t i = 0; i < order.size(); i++)
    if (i == 0 || key(order[i]) != key(order[i - 1])) {
      if (!done.insert(key(order[i])).second) return false;
    }
  return true;
}

}    // namespace

TEST(SweepSequence, FixedOrdersAreTheForwardOrderAndItsReverse)
{
  Points p;
  Rng rng(1);
  SweepSequence forward(SweepOrder::forward, p.forward, p.contacts);
  EXPECT_TRUE(forward.fixed());
  for (int s = 0; s < 3; s++) EXPECT_EQ(forward.next(s, rng), p.forward);
  SweepSequence alternate(SweepOrder::alternate, p.forward, p.contacts);
  const std::vector<int> reversed(p.forward.rbegin(), p.forward.rend());
  EXPECT_EQ(alternate.next(0, rng), p.forward);
  EXPECT_EQ(alternate.next(1, rng), reversed);
  EXPECT_TRUE(alternate.backward(3));
  EXPECT_EQ(alternate.next(2, rng), p.forward);
}

TEST(SweepSequence, RandomOrdersVisitEveryPointOnceInAnOrderOfTheirSeed)
{
  Points p;
  for (SweepOrder order : {SweepOrder::random, SweepOrder::random_cells, SweepOrder::random_tiles}) {
    Rng rng(7), again(7), other(8);
    SweepSequence seq(order, p.forward, p.contacts, &p.tile), same(order, p.forward, p.contacts, &p.tile),
        another(order, p.forward, p.contacts, &p.tile);
    EXPECT_FALSE(seq.fixed());
    std::vector<int> last;
    for (int s = 0; s < 4; s++) {
      const std::vector<int> o = seq.next(s, rng);
      EXPECT_TRUE(is_permutation_of(o, p.forward));
      EXPECT_NE(o, last) << "a new order every sweep";
      EXPECT_EQ(o, same.next(s, again)) << "the same seed, the same orders";
      if (s == 0) EXPECT_NE(o, another.next(s, other)) << "another seed, another order";
      last = o;
    }
  }
}

TEST(SweepSequence, RandomCellsKeepsEachFirstBodysPointsTogetherInTheirOrder)
{
  Points p;
  Rng rng(3);
  SweepSequence seq(SweepOrder::random_cells, p.forward, p.contacts);
  std::set<std::vector<int>> seen;
  for (int s = 0; s < 6; s++) {
    const std::vector<int> &o = seq.next(s, rng);
    EXPECT_TRUE(together(o, [&](int k) { return p.contacts[k].a; }));
    // within a body: the forward order
    for (std::size_t i = 1; i < o.size(); i++)
      if (p.contacts[o[i]].a == p.contacts[o[i - 1]].a) EXPECT_EQ(o[i], o[i - 1] + 1);
    std::vector<int> bodies;
    for (std::size_t i = 0; i < o.size(); i += 6) bodies.push_back(p.contacts[o[i]].a);
    seen.insert(bodies);
  }
  EXPECT_GT(seen.size(), 4u) << "the bodies come in another order at (almost) every sweep";
}

TEST(SweepSequence, RandomTilesKeepsEachTilesPointsTogetherInAnOrderOfTheirOwn)
{
  Points p;
  Rng rng(5);
  SweepSequence seq(SweepOrder::random_tiles, p.forward, p.contacts, &p.tile);
  std::set<std::vector<int>> tile_orders;
  std::map<int, std::set<std::vector<int>>> within;    // per tile, its points' orders
  for (int s = 0; s < 8; s++) {
    const std::vector<int> &o = seq.next(s, rng);
    EXPECT_TRUE(together(o, [&](int k) { return p.tile[k]; }));
    std::vector<int> tiles;
    std::map<int, std::vector<int>> points;
    for (int k : o) {
      if (tiles.empty() || tiles.back() != p.tile[k]) tiles.push_back(p.tile[k]);
      points[p.tile[k]].push_back(k);
    }
    ASSERT_EQ(tiles.size(), 5u);
    tile_orders.insert(tiles);
    for (auto &[t, pts] : points) within[t].insert(pts);
  }
  EXPECT_GT(tile_orders.size(), 4u) << "the tiles come in another order at (almost) every sweep";
  for (auto &[t, orders] : within) EXPECT_GT(orders.size(), 6u) << "tile " << t << "'s points: a new order per sweep";
}

TEST(SweepSequence, RandomTilesWithoutTilesIsRandom)
{
  Points p;
  Rng a(11), b(11);
  SweepSequence tiles(SweepOrder::random_tiles, p.forward, p.contacts), random(SweepOrder::random, p.forward, p.contacts);
  for (int s = 0; s < 3; s++) EXPECT_EQ(tiles.next(s, a), random.next(s, b));
}
