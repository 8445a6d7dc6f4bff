/* BCM core: the random numbers of sample generation and of the random sweep orders.
   std::mt19937_64's output sequence is fixed by the C++ standard, and the conversions below are
   our own (the std distributions are not specified bit for bit), so one seed gives the same
   sample with every compiler, on every MPI rank. */
#ifndef BCM_CORE_RANDOM_H
#define BCM_CORE_RANDOM_H

#include "core/polyhedron.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

namespace bcm {

using Rng = std::mt19937_64;

// uniform in [0, 1): the top 53 bits of one draw
inline double uniform01(Rng &rng) { return double(rng() >> 11) * 0x1.0p-53; }

inline double uniform(Rng &rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// uniform on the unit sphere (Archimedes: z uniform in [-1, 1])
inline Vec3 unit_vector(Rng &rng)
{
  const double z = 2.0 * uniform01(rng) - 1.0;
  const double phi = 2.0 * M_PI * uniform01(rng);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// uniform over the rotations (Shoemake's method)
inline Quat random_rotation(Rng &rng)
{
  const double u1 = uniform01(rng), u2 = 2.0 * M_PI * uniform01(rng), u3 = 2.0 * M_PI * uniform01(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}

// an independent stream for item `index` of a run seeded with `seed` (splitmix64 mixing), so
// that grain k is the same whichever rank builds it
inline Rng stream(std::uint64_t seed, std::uint64_t index)
{
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + index + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return Rng(z);
}

// the n items from v in a random permutation (Fisher-Yates, with uniform01: the same on every
// platform)
template <class T> void shuffle(T *v, int n, Rng &rng)
{
  for (int k = n - 1; k > 0; k--) std::swap(v[k], v[int(uniform01(rng) * (k + 1))]);
}

}    // namespace bcm

#endif
