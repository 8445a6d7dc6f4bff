/* BCM core: fragments and the breakage index. */
#include "core/breakage.h"

#include "core/union_find.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace bcm {

double equivalent_diameter(double v)
{
  return std::cbrt(6.0 * v / M_PI);
}

int label_fragments(int n, const std::vector<std::pair<int, int>> &links, std::vector<int> &fragment)
{
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto &l : links) {
    const int x = find_root(parent, l.first), y = find_root(parent, l.second);
    if (x != y) parent[std::max(x, y)] = std::min(x, y);
  }
  fragment.assign(n, -1);
  std::vector<int> number(n, -1);
  int count = 0;
  for (int i = 0; i < n; i++) {
    const int r = find_root(parent, i);
    if (number[r] < 0) number[r] = count++;
    fragment[i] = number[r];
  }
  return count;
}

double log_area(const std::vector<std::pair<double, double>> &pieces, double d_min, double d_max)
{
  double total = 0.0, area = 0.0;
  for (const auto &p : pieces) total += p.second;
  if (!(total > 0.0)) return 0.0;
  // a piece of size d_k adds its fraction to h from max(d_k, d_min) up to d_max
  for (const auto &p : pieces)
    if (p.first < d_max) area += p.second / total * std::log(d_max / std::max(p.first, d_min));
  return area;
}

double ultimate_log_area(double d_min, double d_max, double alpha)
{
  return (1.0 - std::pow(d_min / d_max, 3.0 - alpha)) / (3.0 - alpha);
}

double breakage_index(const std::vector<std::pair<double, double>> &fragments,
                      const std::vector<std::pair<double, double>> &grains, double d_min, double d_max, double alpha)
{
  const double initial = log_area(grains, d_min, d_max);
  const double potential = ultimate_log_area(d_min, d_max, alpha) - initial;
  if (!(potential > 0.0)) return 0.0;
  return (log_area(fragments, d_min, d_max) - initial) / potential;
}

}    // namespace bcm
