#pragma once
// A fixed set of threads that run jobs in arrival order (internal to server/http). The server has
// two: the quick lane (health, metrics, the page's files, reads) and the work lane (searches,
// uploads, writes), so that a read never waits behind a search. A job that has not started can
// be withdrawn: the session does so when the work lane's queue timeout passes, and answers 503.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace sunroute::http::detail {

class WorkQueue {
 public:
  using Job = std::function<void()>;
  using Ticket = std::uint64_t;  // names a queued job; never reused

  // `threads` >= 1 run the jobs; at most `max_waiting` jobs wait for one (0: no bound).
  WorkQueue(std::size_t threads, std::size_t max_waiting);
  // Jobs that have not started are destroyed unrun; running ones finish; the threads are joined.
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // Queues `job`. Nothing when max_waiting jobs are waiting already (the caller answers 503).
  std::optional<Ticket> submit(Job job);

  // True when the job had not started: it is removed, and destroyed unrun, before this returns.
  // False when a thread has taken it (it runs, or ran) or it was never queued.
  bool withdraw(Ticket ticket);

  std::size_t waiting() const;
  std::size_t threads() const { return threads_.size(); }

 private:
  struct Entry {
    Ticket ticket;
    Job job;
  };
  void work();

  const std::size_t max_waiting_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Entry> queue_;  // guarded by mutex_; tickets ascending
  Ticket next_ticket_ = 1;   // guarded by mutex_
  bool stopping_ = false;    // guarded by mutex_
  std::vector<std::thread> threads_;
};

}  // namespace sunroute::http::detail
