#include "server/api/memory.hpp"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace sunroute::api {

std::uint64_t give_back_memory(std::uint64_t threshold) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const std::uint64_t free_before = mallinfo2().fordblks;
  if (free_before < threshold) return 0;
  // The chunks stay free in their bins; what goes back is their pages.
  return malloc_trim(0) ? free_before : 0;
#else
  (void)threshold;
  return 0;
#endif
}

void limit_arenas(int arenas) {
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, arenas);
#else
  (void)arenas;
#endif
}

}  // namespace sunroute::api
