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

// At most `arenas` glibc arenas for the whole process (unless MALLOC_ARENA_MAX says otherwise),
// set before any thread starts. By default glibc gives each of the server's dozen threads an
// arena of its own, and what one thread frees is reused only by that thread: under a mixed load
// at 32 connections RSS grew 38% in four minutes after warm-up with the default and stayed
// within 4% with two arenas (docs/RELIABILITY.md, "Soak").
inline constexpr int kServerArenas = 2;
void limit_arenas(int arenas = kServerArenas);

}  // namespace sunroute::api
