/* BCM core: fragments and the breakage index (doc/Howto_bcm.rst, "Fragments and breakage").
   A fragment is a set of cells that intact bonds join; its size is the diameter of the sphere
   of its volume. Einav's breakage index compares the grain size distribution by volume h(d)
   with the initial one h_0 (the intact grains) and the ultimate one h*(d) = (d / d_max)^(3 - alpha),
   by their areas over ln d between d_min and d_max:
     B_r = int (h - h_0) dln d / int (h* - h_0) dln d. */
#ifndef BCM_CORE_BREAKAGE_H
#define BCM_CORE_BREAKAGE_H

#include <utility>
#include <vector>

namespace bcm {

// the diameter of the sphere of volume v
double equivalent_diameter(double v);

// the fragment of each of n items that the links (pairs of item indices) join, numbered from 0
// in the order of their first item; returns the number of fragments
int label_fragments(int n, const std::vector<std::pair<int, int>> &links, std::vector<int> &fragment);

// int_{d_min}^{d_max} h(d) dln d for the distribution of the pieces (diameter, volume):
// h(d) is the volume fraction of pieces not larger than d (exact for a step function)
double log_area(const std::vector<std::pair<double, double>> &pieces, double d_min, double d_max);

// the same for h*(d) = (d / d_max)^(3 - alpha)
double ultimate_log_area(double d_min, double d_max, double alpha);

// B_r of the fragments against the grains they come from (both as (diameter, volume)); 0 when
// h* equals h_0 over the range
double breakage_index(const std::vector<std::pair<double, double>> &fragments,
                      const std::vector<std::pair<double, double>> &grains, double d_min, double d_max, double alpha);

}    // namespace bcm

#endif
