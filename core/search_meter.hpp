#pragma once
// The two limits of one search, looked up in one place: its time limit (SearchBudget::
// time_limit_ms from SearchBudget::started) and its memory bound (SearchBudget::max_bytes).
//
// Every loop of an algorithm that can grow with the map (graph building, Dijkstra, label
// expansion, the certificate's relaxed searches, path enumeration) calls out_of_time() with the
// work it did; the clock is read once every kCheckEvery units of work, so a check costs an add
// and a compare. Work units are edges looked at, so the time between two clock reads is bounded
// by a few hundred microseconds whatever the map's density. Memory is counted where a search
// grows (labels, nodes, queues; the graph's cached edges through Graph::memory_bytes) and asked
// before a large allocation with fits(). Both stop the search for good: an algorithm that stops
// answers stopped_plan() or its best plan so far, with Status::budget_exceeded, and
// stats.memory_exceeded when it was the memory (docs/ALGORITHMS.md, "Limits of one search").
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

class SearchMeter {
 public:
  using Clock = std::chrono::steady_clock;
  // Units of work between two reads of the clock (edges, labels, nodes).
  static constexpr std::uint64_t kCheckEvery = 1024;

  explicit SearchMeter(const Graph& graph)
      : graph_(graph),
        budget_(graph.instance().budget),
        deadline_(budget_.started.value_or(Clock::now()) + limit(budget_.time_limit_ms)) {}

  // Adds `work` units; reads the clock when kCheckEvery have gathered since the last read. True
  // once the deadline has passed (and from then on).
  bool out_of_time(std::uint64_t work = 1) {
    if (timed_out_) return true;
    work_ += work;
    if (work_ < next_check_) return false;
    next_check_ = work_ + kCheckEvery;
    timed_out_ = Clock::now() > deadline_;
    return timed_out_;
  }

  // Memory the search holds besides the graph, as the search counts it.
  void add_bytes(std::uint64_t bytes) {
    bytes_ += bytes;
    peak_ = std::max(peak_, total());
    if (total() > budget_.max_bytes) memory_exceeded_ = true;
  }
  void release_bytes(std::uint64_t bytes) { bytes_ -= std::min(bytes, bytes_); }
  // A structure that held `held` bytes now holds `now`: counts the difference, and remembers.
  void hold(std::uint64_t& held, std::uint64_t now) {
    if (now > held)
      add_bytes(now - held);
    else
      release_bytes(held - now);
    held = now;
  }
  // Whether `more` bytes still fit under the bound; if not, the search is over its memory (it
  // asks before allocating, so the allocation never happens).
  bool fits(std::uint64_t more) {
    if (memory_exceeded_) return false;
    if (total() + more <= budget_.max_bytes) return true;
    memory_exceeded_ = true;
    return false;
  }
  // The graph's cached edges count too (they grow as a search asks for them).
  bool out_of_memory() {
    if (!memory_exceeded_ && total() > budget_.max_bytes) memory_exceeded_ = true;
    return memory_exceeded_;
  }

  bool timed_out() const { return timed_out_; }
  bool memory_exceeded() const { return memory_exceeded_; }
  // Either limit: the search must end now.
  bool stopped() { return timed_out_ || out_of_memory(); }
  // The search's own bytes and the graph's; the most it held (a refused ask is not held).
  std::uint64_t total() const { return bytes_ + graph_.memory_bytes(); }
  std::uint64_t peak_bytes() const { return std::max(peak_, total()); }
  std::uint64_t work() const { return work_; }

  // Copies the meter's outcome into a plan's statistics.
  void record(SearchStats& stats) const {
    stats.peak_bytes = std::max(stats.peak_bytes, peak_bytes());
    stats.memory_exceeded = stats.memory_exceeded || memory_exceeded_;
  }
  // Why the search stopped, in words.
  std::string reason() const {
    if (memory_exceeded_)
      return "the search needs more than its memory bound of " + mib(budget_.max_bytes) + " MiB";
    return "the time limit of " + std::to_string(static_cast<long long>(budget_.time_limit_ms)) +
           " ms ran out";
  }

 private:
  static Clock::duration limit(double ms) {
    // A limit beyond a year is no limit; the cap keeps the duration's integer from overflowing.
    const double capped = std::clamp(ms, 0.0, 3.2e10);
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double, std::milli>(capped));
  }
  static std::string mib(std::uint64_t bytes) {
    return std::to_string((bytes + (1u << 20) - 1) >> 20);
  }

  const Graph& graph_;
  const SearchBudget& budget_;
  const Clock::time_point deadline_;
  std::uint64_t work_ = 0, next_check_ = 0;  // the first call reads the clock
  std::uint64_t bytes_ = 0, peak_ = 0;
  bool timed_out_ = false, memory_exceeded_ = false;
};

// The plan of a search that stopped before it found any route: budget_exceeded, no stops, the
// reason, and the meter's statistics.
inline Plan stopped_plan(const SearchMeter& meter, const std::string& what = "any route") {
  Plan plan;
  plan.status = Status::budget_exceeded;
  plan.reason = meter.reason() + " before " + what + " was found";
  meter.record(plan.stats);
  return plan;
}

// What the edges answer (search_too_big) for a plan that ran out of memory before it found any
// route: the bound, what the search was asked to cover, and what to change. `raise` names the
// option that sets the bound where the request came in ("--search-memory").
inline std::string search_too_big_message(const Instance& instance, const Plan& plan,
                                          const std::string& raise) {
  const bool dynamic = instance.charging_model != "static" || !instance.blocks.empty() ||
                       !instance.no_fly.empty() || !instance.charge_factors.empty();
  std::string message = "the search would need more than its memory bound of " +
                        std::to_string((instance.budget.max_bytes + (1u << 20) - 1) >> 20) +
                        " MiB (it held " + std::to_string(plan.stats.peak_bytes >> 20) +
                        " MiB when it stopped) for " + std::to_string(instance.places.size()) +
                        " places";
  if (dynamic) {
    std::ostringstream step;
    step << instance.time_step_min;
    message += " at a time step of " + step.str() + " min";
  }
  message += ": use ";
  if (dynamic) message += "a coarser time_step_min, ";
  message +=
      "fewer places (a smaller map or region), a larger reserve (shorter legs, fewer "
      "neighbours per place), or raise " +
      raise;
  return message;
}

}  // namespace sunroute
