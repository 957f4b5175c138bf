#include "server/api/fleet_changes.hpp"

#include <limits>
#include <optional>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "server/io/fleet_results.hpp"

namespace sunroute::api {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

void collect_changes(const geo::FleetGeoMap& map, const dispatch::Dispatcher& dispatcher,
                     const std::vector<db::MissionRecord>& before,
                     const std::vector<std::string>& uav_names,
                     const std::vector<db::MissionRecord>& fresh, double at_utc_s,
                     db::FleetWrite& write) {
  std::set<dispatch::MissionIndex> touched;
  for (std::size_t m = 0; m < dispatcher.mission_count(); ++m) {
    const auto index = static_cast<dispatch::MissionIndex>(m);
    const dispatch::MissionResult& row = dispatcher.mission(index);
    const std::string plan = io::mission_row_json(map, row, uav_names).dump();
    const bool is_new = m >= before.size();
    if (!is_new && before[m].plan_json == plan) continue;
    db::MissionRecord record = is_new ? fresh.at(m - before.size()) : before[m];
    record.mission_index = static_cast<std::int64_t>(m);
    record.status = std::string(dispatch::to_string(row.status));
    record.plan_json = plan;
    const bool planned = row.status == dispatch::MissionStatus::planned;
    record.store_id = planned ? map.store_ids.at(row.store) : "";
    record.uav_index = planned ? std::optional<std::int64_t>(row.uav) : std::nullopt;
    record.departure_utc_s =
        planned ? std::optional<double>(map.to_utc(row.departure_min)) : std::nullopt;
    record.delivery_utc_s =
        planned ? std::optional<double>(map.to_utc(row.delivery_min)) : std::nullopt;
    record.return_utc_s =
        planned ? std::optional<double>(map.to_utc(row.return_min)) : std::nullopt;

    // History: what happened to the mission in this call.
    std::size_t known_reroutes = 0;
    std::string old_status;
    if (!is_new) {
      const json old = json::parse(before[m].plan_json);
      known_reroutes = old.contains("reroutes") ? old["reroutes"].size() : 0;
      old_status = old.value("status", "");
    }
    std::vector<db::MissionEvent> events;
    auto event = [&](double at, std::string kind, std::string reason, std::string detail) {
      db::MissionEvent e;
      e.mission_index = static_cast<std::int64_t>(m);
      e.at_utc_s = at;
      e.kind = std::move(kind);
      e.reason = std::move(reason);
      e.detail = std::move(detail);
      events.push_back(std::move(e));
    };
    if (is_new) {
      if (planned)
        event(at_utc_s, "planned", "",
              "from " + record.store_id + " with " + uav_names.at(row.uav) + ", delivery at " +
                  geo::format_iso8601_utc(map.to_utc(row.delivery_min)));
      if (planned && row.delay_days > 0)
        event(at_utc_s, "delayed", "delayed",
              std::to_string(row.delay_days) + " day(s) after its release");
    }
    for (std::size_t r = is_new ? 0 : known_reroutes; r < row.reroutes.size(); ++r) {
      const dispatch::Reroute& reroute = row.reroutes[r];
      event(map.to_utc(reroute.at_min),
            reroute.reason == dispatch::RerouteReason::delayed ? "delayed" : "rerouted",
            std::string(dispatch::to_string(reroute.reason)), reroute.detail);
    }
    // A plan that changed without a reroute of the dispatcher's own: the replay after a restart
    // differs from what the store had (a search that hit its wall-clock budget).
    if (!is_new && events.empty() && planned)
      event(at_utc_s, "replanned", "replay", "the replay of the fleet's log gave another plan");
    if (!planned && (is_new || old_status != record.status))
      event(at_utc_s, "undeliverable", "", row.reason);
    if (!events.empty()) events.back().plan_json = plan;
    for (db::MissionEvent& e : events)
      write.events.push_back(std::move(e));
    if (!is_new) write.replace_reservations_of.push_back(static_cast<std::int64_t>(m));
    touched.insert(index);
    write.missions.push_back(std::move(record));
  }
  if (touched.empty()) return;
  // The dispatcher joins a UAV's touching spans at a place into one stay.
  for (const dispatch::Reservation& r : dispatcher.reservations(-kInf, kInf)) {
    if (!touched.count(r.mission)) continue;
    db::ReservationRecord record;
    record.place_id = map.id(r.place);
    record.mission_index = r.mission;
    record.uav_index = r.uav;
    record.from_utc_s = map.to_utc(r.from_min);
    record.to_utc_s = map.to_utc(r.to_min);
    write.reservations.push_back(std::move(record));
  }
}

}  // namespace sunroute::api
