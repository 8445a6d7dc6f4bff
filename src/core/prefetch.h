/* BCM core: hints that bring memory a sweep is about to read into the caches. A sweep in random
   order reads each point's bodies and its blocks' K^-1 columns from anywhere in memory; asked for
   a few points ahead, those reads overlap with the updates in between instead of stalling them
   (doc/Howto_bcm.rst, "What a step costs"). A hint changes no result. */
#ifndef BCM_CORE_PREFETCH_H
#define BCM_CORE_PREFETCH_H

#include <cstddef>

namespace bcm {

constexpr std::size_t CACHE_LINE = 64;

// ask for the cache lines of [p, p + bytes), to be read (write: to be written)
inline void prefetch_bytes(const void *p, std::size_t bytes, bool write = false)
{
#if defined(__GNUC__)
  const char *c = static_cast<const char *>(p);
  for (std::size_t o = 0; o < bytes; o += CACHE_LINE) {
    if (write) __builtin_prefetch(c + o, 1);
    else __builtin_prefetch(c + o, 0);
  }
  if (bytes > 0) __builtin_prefetch(c + bytes - 1, write ? 1 : 0);
#else
  (void) p, (void) bytes, (void) write;
#endif
}

}    // namespace bcm

#endif
