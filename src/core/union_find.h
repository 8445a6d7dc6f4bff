/* BCM core: the root of i in a disjoint-set forest `parent` (path halving), for the grains and
   fragments that bonds join. */
#ifndef BCM_CORE_UNION_FIND_H
#define BCM_CORE_UNION_FIND_H

#include <vector>

namespace bcm {

inline int find_root(std::vector<int> &parent, int i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}    // namespace bcm

#endif
