/* BCM core: the order of each sweep's points. */
#include "core/sweep_sequence.h"

#include <algorithm>
#include <numeric>
#include <utility>

namespace bcm {

SweepSequence::SweepSequence(SweepOrder order_, std::vector<int> swept_, const std::vector<SolverContact> &contacts,
                             const std::vector<int> *tile_of) :
    order(order_), swept(std::move(swept_))
{
  if (order == SweepOrder::random_tiles && !tile_of) order = SweepOrder::random;
  if (order == SweepOrder::alternate) reversed.assign(swept.rbegin(), swept.rend());
  if (order == SweepOrder::random_tiles)
    std::stable_sort(swept.begin(), swept.end(), [&](int x, int y) { return (*tile_of)[x] < (*tile_of)[y]; });
  // a run: the points of one first body (random_cells) or of one tile (random_tiles)
  auto same_run = [&](int x, int y) {
    return order == SweepOrder::random_cells ? contacts[x].a == contacts[y].a : (*tile_of)[x] == (*tile_of)[y];
  };
  if (order == SweepOrder::random_cells || order == SweepOrder::random_tiles) {
    for (std::size_t k = 0; k < swept.size(); k++)
      if (k == 0 || !same_run(swept[k], swept[k - 1])) run_start.push_back(int(k));
    run_start.push_back(int(swept.size()));
    runs.resize(run_start.size() - 1);
    std::iota(runs.begin(), runs.end(), 0);
  }
  shuffled = swept;
}

const std::vector<int> &SweepSequence::next(int sweep, Rng &rng)
{
  switch (order) {
    case SweepOrder::forward:
      return swept;
    case SweepOrder::alternate:
      return backward(sweep) ? reversed : swept;
    case SweepOrder::random:
      shuffle(shuffled.data(), int(shuffled.size()), rng);
      return shuffled;
    case SweepOrder::random_cells:
    case SweepOrder::random_tiles:
      shuffle(runs.data(), int(runs.size()), rng);
      shuffled.clear();
      for (int r : runs) {
        const int n = run_start[r + 1] - run_start[r];
        shuffled.insert(shuffled.end(), swept.begin() + run_start[r], swept.begin() + run_start[r + 1]);
        if (order == SweepOrder::random_tiles) shuffle(shuffled.data() + shuffled.size() - n, n, rng);
      }
      return shuffled;
  }
  return swept;
}

}    // namespace bcm
