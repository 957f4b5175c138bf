#include "server/http/work_queue.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace sunroute::http::detail {

WorkQueue::WorkQueue(std::size_t threads, std::size_t max_waiting) : max_waiting_(max_waiting) {
  if (threads == 0) throw std::invalid_argument("a WorkQueue needs at least one thread");
  threads_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i)
    threads_.emplace_back([this] { work(); });
}

WorkQueue::~WorkQueue() {
  std::deque<Entry> unrun;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    unrun.swap(queue_);
  }
  changed_.notify_all();
  for (std::thread& thread : threads_)
    thread.join();
  // `unrun` goes last, outside the lock: a job's destructor may release what queues work here.
}

std::optional<WorkQueue::Ticket> WorkQueue::submit(Job job) {
  Ticket ticket = 0;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || (max_waiting_ > 0 && queue_.size() >= max_waiting_)) return std::nullopt;
    ticket = next_ticket_++;
    queue_.push_back(Entry{ticket, std::move(job)});
  }
  changed_.notify_one();
  return ticket;
}

bool WorkQueue::withdraw(Ticket ticket) {
  Job withdrawn;
  {
    std::lock_guard lock(mutex_);
    const auto entry =
        std::lower_bound(queue_.begin(), queue_.end(), ticket,
                         [](const Entry& queued, Ticket wanted) { return queued.ticket < wanted; });
    if (entry == queue_.end() || entry->ticket != ticket) return false;
    withdrawn = std::move(entry->job);
    queue_.erase(entry);
  }
  return true;  // `withdrawn` is destroyed here, outside the lock
}

std::size_t WorkQueue::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void WorkQueue::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front().job);
      queue_.pop_front();
    }
    try {
      job();
    } catch (...) {
      // The session's job catches what the handler throws; what is left (no memory to post the
      // answer) loses that one answer, and the connection times out: the thread goes on.
    }
  }
}

}  // namespace sunroute::http::detail
