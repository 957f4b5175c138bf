#pragma once
// Giving freed heap back to the system after a request that used a lot of it (a big search).
//
// glibc keeps what a program frees in its arenas (one per worker thread) for the next
// allocation; only the top of an arena goes back by itself. A search that held gigabytes of
// labels and edges in blocks below the mmap threshold (which glibc raises as large blocks are
// freed) leaves them all resident after it ends: the issue measured 3.5 GB still held 40 minutes
// after a 4.9 GB search. After each request the router asks how much lies free in the arenas
// (mallinfo2, microseconds) and, above kGiveBackBytes, calls malloc_trim(0), which returns the
// free pages of every arena (madvise), not only their tops.
#include <cstdint>

namespace sunroute::api {

inline constexpr std::uint64_t kGiveBackBytes = std::uint64_t{64} << 20;

// Returns the free heap whose pages were handed back, in bytes (0 when it was below
// `threshold`, when there was nothing to return, or without glibc).
std::uint64_t give_back_memory(std::uint64_t threshold = kGiveBackBytes);

}  // namespace sunroute::api
