// The independent capacity validator. Deliberately shares no code with ledger.cpp: spans are
// rebuilt from the stops, merged per UAV, and counted with a heap of end times at every start
// (the most closed intervals overlapping at once is reached at some interval's start).
#include "core/dispatch/occupancy.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <sstream>

namespace sunroute::dispatch {
namespace {

// A UAV at its own store takes no capacity there (the store holds its whole fleet).
void add_plan(const std::vector<Stop>& stops, const MissionResult& row, PlaceIndex home,
              std::vector<Reservation>& out) {
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const Stop& stop = stops[i];
    if (stop.place == home) continue;
    const Minutes to = i + 1 == stops.size() ? stop.arrive_min : stop.depart_min;
    out.push_back({stop.place, stop.arrive_min, to, row.mission, row.uav});
  }
}

// Spans of one UAV at one place that touch or overlap become one.
std::vector<Reservation> merge(std::vector<Reservation> spans) {
  std::sort(spans.begin(), spans.end(), [](const Reservation& a, const Reservation& b) {
    if (a.place != b.place) return a.place < b.place;
    if (a.uav != b.uav) return a.uav < b.uav;
    return a.from_min < b.from_min;
  });
  std::vector<Reservation> out;
  for (const Reservation& s : spans) {
    if (!out.empty() && out.back().place == s.place && out.back().uav == s.uav &&
        s.from_min <= out.back().to_min) {
      out.back().to_min = std::max(out.back().to_min, s.to_min);
      continue;
    }
    out.push_back(s);
  }
  return out;
}

struct Peak {
  std::uint32_t count = 0;
  Minutes at_min = 0;
};

// Per place: the most spans overlapping at once, and the first moment it is reached.
std::vector<Peak> peaks(std::size_t places, const std::vector<Reservation>& merged) {
  std::vector<std::vector<std::pair<Minutes, Minutes>>> by_place(places);
  for (const Reservation& r : merged)
    by_place[r.place].push_back({r.from_min, r.to_min});
  std::vector<Peak> out(places);
  for (std::size_t p = 0; p < places; ++p) {
    auto& spans = by_place[p];
    std::sort(spans.begin(), spans.end());
    std::priority_queue<Minutes, std::vector<Minutes>, std::greater<>> ends;
    for (const auto& [from, to] : spans) {
      while (!ends.empty() && ends.top() < from)
        ends.pop();
      ends.push(to);
      if (ends.size() > out[p].count) out[p] = {static_cast<std::uint32_t>(ends.size()), from};
    }
  }
  return out;
}

PlaceIndex home_of(const FleetMap& map, const MissionResult& row) {
  return row.store < map.stores.size() ? map.stores[row.store].place : static_cast<PlaceIndex>(-1);
}

std::vector<Reservation> all_spans(const FleetMap& map, std::span<const MissionResult> rows) {
  std::vector<Reservation> spans;
  for (const MissionResult& row : rows) {
    if (row.status != MissionStatus::planned) continue;
    add_plan(row.outbound, row, home_of(map, row), spans);
    add_plan(row.inbound, row, home_of(map, row), spans);
  }
  return merge(std::move(spans));
}

}  // namespace

std::vector<Reservation> ground_spans(const MissionResult& row) {
  std::vector<Reservation> spans;
  add_plan(row.outbound, row, static_cast<PlaceIndex>(-1), spans);
  add_plan(row.inbound, row, static_cast<PlaceIndex>(-1), spans);
  return merge(std::move(spans));
}

std::vector<std::uint32_t> max_occupancy(const FleetMap& map, std::span<const MissionResult> rows) {
  std::vector<std::uint32_t> out;
  for (const Peak& peak : peaks(map.places.size(), all_spans(map, rows)))
    out.push_back(peak.count);
  return out;
}

std::vector<std::string> capacity_violations(const FleetMap& map,
                                             std::span<const MissionResult> rows) {
  std::vector<std::string> out;
  const auto spans = all_spans(map, rows);
  const auto found = peaks(map.places.size(), spans);
  for (PlaceIndex p = 0; p < map.places.size(); ++p) {
    const std::uint32_t capacity = map.places[p].capacity;
    if (found[p].count <= capacity) continue;
    std::ostringstream line;
    line << "place " << map.places[p].id << " holds " << found[p].count << " UAVs at minute "
         << found[p].at_min << ", capacity " << capacity;
    out.push_back(line.str());
  }
  for (const Reservation& r : spans)
    for (const TimeWindow& w : map.places[r.place].closed)
      if (w.meets(r.from_min, r.to_min)) {
        std::ostringstream line;
        line << "mission " << r.mission << " is on the ground at " << map.places[r.place].id
             << " during [" << r.from_min << ", " << r.to_min << "], closed [" << w.from_min << ", "
             << w.to_min << ")";
        out.push_back(line.str());
      }
  return out;
}

}  // namespace sunroute::dispatch
