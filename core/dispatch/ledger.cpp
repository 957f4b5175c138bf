#include "core/dispatch/ledger.hpp"

#include <algorithm>
#include <limits>

namespace sunroute::dispatch {
namespace {

struct Span {
  Minutes from, to;
};

// One UAV's spans merged where they touch, for every UAV but `skip` (kNoUav: none skipped).
constexpr UavIndex kNoUav = std::numeric_limits<UavIndex>::max();
std::vector<Span> merged_by_uav(std::span<const LedgerEntry> entries, UavIndex skip) {
  std::vector<LedgerEntry> sorted;
  sorted.reserve(entries.size());
  for (const LedgerEntry& e : entries)
    if (e.uav != skip) sorted.push_back(e);
  std::sort(sorted.begin(), sorted.end(), [](const LedgerEntry& a, const LedgerEntry& b) {
    return a.uav != b.uav ? a.uav < b.uav : a.from_min < b.from_min;
  });
  std::vector<Span> out;
  for (std::size_t i = 0; i < sorted.size();) {
    Span span{sorted[i].from_min, sorted[i].to_min};
    std::size_t j = i + 1;
    for (; j < sorted.size() && sorted[j].uav == sorted[i].uav; ++j) {
      if (sorted[j].from_min <= span.to) {
        span.to = std::max(span.to, sorted[j].to_min);
      } else {
        out.push_back(span);
        span = {sorted[j].from_min, sorted[j].to_min};
      }
    }
    out.push_back(span);
    i = j;
  }
  return out;
}

// Stretches [start, end] (closed) where at least `threshold` spans overlap.
std::vector<Span> stretches(const std::vector<Span>& spans, std::uint32_t threshold) {
  std::vector<std::pair<Minutes, int>> events;
  events.reserve(2 * spans.size());
  for (const Span& s : spans) {
    events.push_back({s.from, +1});
    events.push_back({s.to, -1});
  }
  // Closed spans: at one instant arrivals count before departures.
  std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  });
  std::vector<Span> out;
  std::int64_t count = 0;
  Minutes start = 0;
  for (const auto& [t, delta] : events) {
    const std::int64_t before = count;
    count += delta;
    if (before < threshold && count >= threshold) start = t;
    if (before >= threshold && count < threshold) out.push_back({start, t});
  }
  return out;
}

}  // namespace

void Ledger::add(MissionIndex mission, UavIndex uav, PlaceIndex place, Minutes from_min,
                 Minutes to_min) {
  places_[place].push_back({from_min, to_min, mission, uav});
  if (by_mission_.size() <= mission) by_mission_.resize(mission + 1);
  auto& touched = by_mission_[mission];
  if (std::find(touched.begin(), touched.end(), place) == touched.end()) touched.push_back(place);
}

void Ledger::remove(MissionIndex mission) {
  if (by_mission_.size() <= mission) return;
  for (PlaceIndex place : by_mission_[mission]) {
    auto& entries = places_[place];
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [mission](const LedgerEntry& e) { return e.mission == mission; }),
                  entries.end());
  }
  by_mission_[mission].clear();
}

void Ledger::full_windows(PlaceIndex place, std::uint32_t capacity, UavIndex uav, Minutes from_min,
                          Minutes margin, std::vector<TimeWindow>& out) const {
  const auto& entries = places_[place];
  if (entries.size() < capacity) return;
  for (const Span& s : stretches(merged_by_uav(entries, uav), capacity))
    if (s.to + margin >= from_min) out.push_back({s.from - margin, s.to + margin});
}

std::optional<Overfull> Ledger::first_overfull(PlaceIndex place, std::uint32_t capacity,
                                               Minutes from_min) const {
  const auto& entries = places_[place];
  if (entries.size() <= capacity) return std::nullopt;
  const auto over = stretches(merged_by_uav(entries, kNoUav), capacity + 1);
  const auto first = std::find_if(over.begin(), over.end(),
                                  [from_min](const Span& s) { return s.to >= from_min; });
  if (first == over.end()) return std::nullopt;
  Overfull found{std::max(first->from, from_min), first->to, {}};
  for (const LedgerEntry& e : entries)
    if (e.from_min <= found.at_min && found.at_min <= e.to_min) found.present.push_back(e.mission);
  std::sort(found.present.begin(), found.present.end());
  found.present.erase(std::unique(found.present.begin(), found.present.end()), found.present.end());
  return found;
}

}  // namespace sunroute::dispatch
