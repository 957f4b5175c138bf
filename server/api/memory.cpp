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

bool Pacer::due(std::chrono::steady_clock::time_point now) {
  const std::int64_t at = now.time_since_epoch().count();
  std::int64_t next = next_.load(std::memory_order_relaxed);
  // One winner per period: the caller whose exchange moves `next` on.
  while (at >= next)
    if (next_.compare_exchange_weak(next, at + every_, std::memory_order_relaxed)) return true;
  return false;
}

std::uint64_t give_back_memory_now_and_then() {
  static Pacer pacer(kGiveBackEvery);
  return pacer.due(std::chrono::steady_clock::now()) ? give_back_memory() : 0;
}

void limit_arenas(int arenas) {
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, arenas);
#else
  (void)arenas;
#endif
}

}  // namespace sunroute::api
