#pragma once
// Giving freed heap back to the system after a request that used a lot of it (a big search).
//
// glibc keeps what a program frees in its arenas (one per worker thread) for the next
// allocation; only the top of an arena goes back by itself. A search that held gigabytes of
// labels and edges in blocks below the mmap threshold (which glibc raises as large blocks are
// freed) leaves them all resident after it ends: the issue measured 3.5 GB still held 40 minutes
// after a 4.9 GB search. After each request the router asks how much lies free in the arenas
// (mallinfo2), at most every kGiveBackEvery, and, above kGiveBackBytes, calls malloc_trim(0),
// which returns the free pages of every arena (madvise), not only their tops.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace sunroute::api {

inline constexpr std::uint64_t kGiveBackBytes = std::uint64_t{64} << 20;

// Returns the free heap whose pages were handed back, in bytes (0 when it was below
// `threshold`, when there was nothing to return, or without glibc).
std::uint64_t give_back_memory(std::uint64_t threshold = kGiveBackBytes);

// mallinfo2 is not free: it locks every arena and walks all its free chunks, and with the
// process's two arenas every other thread's malloc waits meanwhile. Asked after every request it
// halved the solves and cut static routes to a third at 64 connections (docs/PERFORMANCE.md,
// HTTP). So the router asks at most once per kGiveBackEvery; a big search's heap goes back within
// that time of its end (the issue was 40 minutes).
inline constexpr std::chrono::milliseconds kGiveBackEvery{250};

// True for the one caller, of any number of threads, whose `now` is the first at least `every`
// after the last time it was true (and for the first call).
class Pacer {
 public:
  explicit Pacer(std::chrono::nanoseconds every) : every_(every.count()) {}
  bool due(std::chrono::steady_clock::time_point now);

 private:
  const std::int64_t every_;                                                  // ns
  std::atomic<std::int64_t> next_{std::numeric_limits<std::int64_t>::min()};  // ns since epoch
};

// give_back_memory(), at most once per kGiveBackEvery in the process.
std::uint64_t give_back_memory_now_and_then();

// At most `arenas` glibc arenas for the whole process (unless MALLOC_ARENA_MAX says otherwise),
// set before any thread starts. By default glibc gives each of the server's dozen threads an
// arena of its own, and what one thread frees is reused only by that thread: under a mixed load
// at 32 connections RSS grew 38% in four minutes after warm-up with the default and stayed
// within 4% with two arenas (docs/RELIABILITY.md, "Soak").
inline constexpr int kServerArenas = 2;
void limit_arenas(int arenas = kServerArenas);

}  // namespace sunroute::api
