// FleetService's writes (missions, weather and closure reports) and the closures it lists: each
// write checks its request against the fleet with_fleet gives it, then adopts, plans and commits.
#include "server/api/fleet_service.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "server/api/fleet_state.hpp"
#include "server/io/fleet_snapshot.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The day of the fleet's clock a time is on (as the dispatcher counts delays).
long dispatch_day(Minutes t) {
  return static_cast<long>(std::floor(t / dispatch::kDayMin));
}

std::string ref_for(std::size_t index) {
  return "#" + std::to_string(index + 1);
}

std::string at(const std::string& where, const std::string& field) {
  return where + "/" + field;
}

std::string days_text(double days) {
  std::ostringstream text;
  text << days << (days == 1 ? " day" : " days");
  return text.str();
}

// Every time a write brings moves the fleet's clock there for good, so none may be further than
// --fleet-days-ahead after it: 422 "<what> more than N days after the fleet's clock (T; ...)".
void check_days_ahead(const geo::FleetGeoMap& map, Minutes clock_min, double days_ahead, Minutes t,
                      const std::string& what, const std::string& why, const std::string& pointer) {
  if (t <= clock_min + days_ahead * dispatch::kDayMin) return;
  fail(ErrorCode::invalid_value,
       what + " more than " + days_text(days_ahead) + " after the fleet's clock (" +
           geo::format_iso8601_utc(map.to_utc(clock_min)) + "; sunroute serve --fleet-days-ahead)" +
           why,
       pointer);
}

}  // namespace

FleetOutcome FleetService::add_missions(std::int64_t map_id, const MissionsRequest& request) {
  const auto routing = maps_(map_id);
  if (request.missions.empty())
    fail(ErrorCode::invalid_value, "no missions", request.pointer_prefix);
  if (request.missions.size() > config_.max_missions_per_request)
    fail(ErrorCode::too_big,
         std::to_string(request.missions.size()) + " missions in one request; this server takes " +
             std::to_string(config_.max_missions_per_request) + " at a time",
         request.pointer_prefix);
  // A new fleet: the map as it is now, on the clock of the first release's day.
  Access access;
  access.adding_missions = request.missions.size();
  access.routing = routing.get();
  access.day_utc_s = kInf;
  for (const geo::MissionSpec& spec : request.missions)
    access.day_utc_s = std::min(access.day_utc_s, spec.release);
  if (request.now) access.day_utc_s = std::min(access.day_utc_s, *request.now);
  return with_fleet(map_id, access, [&](Fleet& fleet, Draft& draft) {
    geo::FleetGeoMap& map = draft.map;

    // Meaning: ids, stores, times (JSON pointers into the request).
    std::set<std::string> batch_refs;
    std::vector<dispatch::Mission> missions;
    std::vector<db::MissionRecord> fresh;
    Minutes earliest = kInf;
    const std::size_t first_index = fleet.records.size();
    for (std::size_t i = 0; i < request.missions.size(); ++i) {
      const geo::MissionSpec& spec = request.missions[i];
      const std::string where = request.pointer_prefix.empty()
                                    ? std::string()
                                    : request.pointer_prefix + "/" + std::to_string(i);
      if (!spec.to.empty()) {
        const auto place = map.place(spec.to);
        if (!place || map.is_point[*place])
          fail(ErrorCode::unknown_place,
               "no landing place \"" + spec.to + "\" on map " + std::to_string(map_id),
               at(where, "to"));
        if (map.is_store[*place])
          fail(ErrorCode::invalid_value,
               "\"" + spec.to + "\" is a store, not a landing place to deliver to",
               at(where, "to"));
      }
      if (!spec.store.empty() && !map.store(spec.store))
        fail(ErrorCode::unknown_place, "no store \"" + spec.store + "\"", at(where, "store"));
      if (map.to_core(spec.release) < 0)
        fail(ErrorCode::invalid_value,
             "the release is before the fleet's first day (" +
                 geo::format_iso8601_utc(map.clock.origin) + ", 06:00 local time)",
             at(where, "release"));
      // A batch is planned at its earliest release at the latest, which moves the clock there.
      check_days_ahead(map, draft.clock_min, config_.days_ahead, map.to_core(spec.release),
                       "the release is", ": post it nearer the time", at(where, "release"));
      const std::string ref = spec.id.empty() ? ref_for(first_index + i) : spec.id;
      if (fleet.refs.count(ref))
        fail(ErrorCode::conflict, "the map's fleet has a mission \"" + ref + "\" already",
             at(where, "id"));
      if (!batch_refs.insert(ref).second)
        fail(ErrorCode::duplicate_id, "mission id \"" + ref + "\" twice", at(where, "id"));
      geo::MissionSpec named = spec;
      named.id = ref;
      dispatch::Mission mission = geo::to_mission(map, named);  // a point becomes a place
      earliest = std::min(earliest, mission.release_min);
      db::MissionRecord record;
      record.client_ref = ref;
      if (spec.point)
        record.dest_point = spec.point;
      else
        record.dest_place_id = spec.to;
      record.release_utc_s = spec.release;
      record.weight = spec.weight;
      record.fixed_store_id = spec.store;
      fresh.push_back(std::move(record));
      missions.push_back(std::move(mission));
    }
    Minutes now = std::max(draft.clock_min, earliest);
    if (request.now) {
      now = map.to_core(*request.now);
      if (now < draft.clock_min)
        fail(ErrorCode::invalid_value,
             "the fleet's clock is at " + geo::format_iso8601_utc(map.to_utc(draft.clock_min)) +
                 " already: \"now\" cannot go back",
             "/now");
      if (now < 0)
        fail(ErrorCode::invalid_value, "\"now\" is before the fleet's first day", "/now");
      check_days_ahead(map, draft.clock_min, config_.days_ahead, now, "\"now\" is", "", "/now");
    }
    // A mission released more days before `now` than it may wait could only be undeliverable.
    for (std::size_t i = 0; i < missions.size(); ++i) {
      const auto late = static_cast<double>(dispatch_day(now)) -
                        static_cast<double>(dispatch_day(missions[i].release_min));
      if (late > draft.settings.max_delay_days)
        fail(ErrorCode::invalid_value,
             "the release is " + days_text(late) + " before the day the fleet plans it on (" +
                 geo::format_iso8601_utc(map.to_utc(now)) + "), and a mission waits at most " +
                 days_text(draft.settings.max_delay_days) + ": it could only be undeliverable",
             at(request.pointer_prefix.empty() ? std::string()
                                               : request.pointer_prefix + "/" + std::to_string(i),
                "release"));
    }

    // Plan. The live state runs ahead of the store until the commit; any failure on the way
    // leaves it to be replayed from the store.
    const std::size_t known_places = fleet.map.fleet.places.size();
    const bool new_places = !draft.creating && map.fleet.places.size() != known_places;
    adopt(fleet, draft);
    // Delivery points the missions brought: added to the dispatcher as they come, no other route
    // uses them, so the state is the one a replay on the grown map (the new snapshot) gives.
    for (std::size_t p = known_places; new_places && p < map.fleet.places.size(); ++p)
      fleet.dispatcher->add_place(map.fleet.places[p], map.fleet.region[p]);
    within_time_limit(fleet, "planning these missions", ": post fewer at a time",
                      [&] { fleet.dispatcher->add_missions(missions, now); });

    ordered_json payload{{"missions", ordered_json::array()}};
    for (const dispatch::Mission& m : missions)
      payload["missions"].push_back(io::core_mission_json(m));
    db::FleetWrite write = write_for(fleet, draft, "missions", now, payload.dump(), fresh);
    if (new_places) write.snapshot_json = fleet.snapshot();
    return commit(fleet, write);
  });
}

FleetOutcome FleetService::report_weather(std::int64_t map_id,
                                          std::vector<geo::WeatherArea> areas) {
  const auto routing = maps_(map_id);
  // A new fleet: the map as it is now, its clock at the first report's arrival.
  Access access;
  access.routing = routing.get();
  access.day_utc_s = kInf;
  for (const geo::WeatherArea& area : areas)
    access.day_utc_s = std::min(access.day_utc_s, area.arrival.value_or(area.from));
  access.clock_from_day = true;
  return with_fleet(map_id, access, [&](Fleet& fleet, Draft& draft) {
    const geo::FleetGeoMap& map = draft.map;
    const Minutes clock_min = draft.clock_min;
    // Reports without an id are numbered after the map's stored ones (under the fleet's lock, so
    // two requests cannot both take the same number).
    const std::size_t stored = database_.weather_reports(map_id).size();
    for (std::size_t a = 0; a < areas.size(); ++a)
      if (!areas[a].id_given) areas[a].id = "W" + std::to_string(stored + a + 1);
    // Meaning against the fleet: arrivals at or after its clock, windows not over.
    std::vector<std::vector<dispatch::WeatherReport>> reports;
    Minutes latest = clock_min;
    for (geo::WeatherArea& area : areas) {
      const std::string where = area.where == "the report" ? "" : area.where;
      const std::string properties = where + "/properties";
      if (area.arrival) {
        if (map.to_core(*area.arrival) < clock_min)
          fail(ErrorCode::invalid_value,
               "the fleet's clock is at " + geo::format_iso8601_utc(map.to_utc(clock_min)) +
                   " already: a report cannot arrive before it",
               properties + "/arrival");
        check_days_ahead(map, clock_min, config_.days_ahead, map.to_core(*area.arrival),
                         "the report arrives", ": it would move the clock there",
                         properties + "/arrival");
      } else {
        area.arrival = map.to_utc(clock_min);
      }
      if (map.to_core(area.to) <= clock_min)
        fail(ErrorCode::invalid_value,
             "the window ends before the fleet's clock (" +
                 geo::format_iso8601_utc(map.to_utc(clock_min)) + ")",
             properties + "/to");
      if (map.to_core(area.from) < -dispatch::kDayMin)
        fail(ErrorCode::invalid_value,
             "the window starts more than a day before the fleet's first day",
             properties + "/from");
      try {
        reports.push_back(geo::to_weather_reports(map, area));
      } catch (const geo::GeoError& error) {
        const std::string message = error.what();
        const auto colon = message.find(": ");
        fail(ErrorCode::invalid_value,
             colon == std::string::npos ? message : message.substr(colon + 2),
             where + "/" + error.where().field);
      }
      latest = std::max(latest, map.to_core(*area.arrival));
    }

    // What the core can plan with: every zone and cloud factor still in force at each report's
    // arrival, these reports' parts included (a fleet's own before it is adopted; a new one has
    // nothing reported yet, so its check waits for its dispatcher).
    std::vector<dispatch::WeatherReport> parts;
    std::vector<std::pair<std::size_t, std::size_t>> part_of;  // (area, part)
    for (std::size_t a = 0; a < reports.size(); ++a)
      for (std::size_t k = 0; k < reports[a].size(); ++k) {
        parts.push_back(reports[a][k]);
        part_of.emplace_back(a, k);
      }
    auto check_parts = [&](const dispatch::Dispatcher& dispatcher) {
      const auto problem = dispatcher.weather_problem(parts);
      if (!problem) return;
      const auto [a, k] = part_of.at(problem->index);
      const std::string where = areas[a].where == "the report" ? "" : areas[a].where;
      const bool multi = reports[a].size() > 1;
      const std::string part = multi ? " (part " + std::to_string(k + 1) + " of " +
                                           std::to_string(reports[a].size()) + ")"
                                     : "";
      fail(ErrorCode::invalid_value, "report " + areas[a].id + part + ": " + problem->message,
           problem->field == "area"
               ? where + "/geometry/coordinates" + (multi ? "/" + std::to_string(k) : "")
               : where + "/geometry");
    };
    if (!draft.creating) check_parts(*fleet.dispatcher);
    adopt(fleet, draft);
    if (draft.creating) check_parts(*fleet.dispatcher);
    std::vector<std::set<dispatch::MissionIndex>> changed(areas.size());
    ordered_json payload{{"reports", ordered_json::array()}};
    within_time_limit(fleet, "re-planning after this report", "", [&] {
      for (std::size_t a = 0; a < areas.size(); ++a)
        for (const dispatch::WeatherReport& report : reports[a]) {
          for (dispatch::MissionIndex m : fleet.dispatcher->report_weather(report))
            changed[a].insert(m);
          payload["reports"].push_back(io::core_weather_json(report));
        }
    });

    db::FleetWrite write = write_for(fleet, draft, "weather", latest, payload.dump(), {});
    for (std::size_t a = 0; a < areas.size(); ++a) {
      const geo::WeatherArea& area = areas[a];
      db::WeatherRecord record;
      record.client_ref = area.id;
      record.kind = std::string(dispatch::to_string(area.kind));
      if (area.kind == dispatch::WeatherKind::cloud) record.factor = area.factor;
      record.from_utc_s = area.from;
      record.to_utc_s = area.to;
      record.arrival_utc_s = *area.arrival;
      record.area = area.polygons;
      record.changed_mission_indices.assign(changed[a].begin(), changed[a].end());
      write.weather.push_back(std::move(record));
    }
    return commit(fleet, write);
  });
}

FleetOutcome FleetService::report_closures(std::int64_t map_id,
                                           std::vector<ClosureSpec>& closures) {
  maps_(map_id);  // 404 first
  if (closures.empty()) fail(ErrorCode::invalid_value, "no closures", "/closures");
  Access access;  // no fleet, no closures
  access.no_fleet =
      "closures are reported to a running fleet (post missions first); the map's own closures are "
      "PATCH /api/v1/maps/" +
      std::to_string(map_id) + "/landing-places/{place}";
  return with_fleet(map_id, access, [&](Fleet& fleet, Draft& draft) {
    const geo::FleetGeoMap& map = draft.map;
    // Meaning against the fleet: landing places, windows not over, arrivals not before its clock.
    std::set<std::string> known_ids;
    for (const db::FleetInput& input : fleet.log)
      if (input.kind == "closure") {
        const json payload = json::parse(input.payload_json);
        for (const json& r : payload.at("closures"))
          known_ids.insert(r.at("id").get<std::string>());
      }
    const std::size_t known = known_ids.size();
    std::set<std::string> batch_ids;
    std::vector<dispatch::ClosureReport> reports;
    Minutes latest = draft.clock_min;
    for (std::size_t i = 0; i < closures.size(); ++i) {
      ClosureSpec& c = closures[i];
      const auto place = map.place(c.place);
      if (!place || map.is_point[*place])
        fail(ErrorCode::unknown_place,
             "no landing place \"" + c.place + "\" on map " + std::to_string(map_id),
             at(c.where, "place"));
      if (map.is_store[*place])
        fail(ErrorCode::invalid_value,
             "\"" + c.place + "\" is a store; only landing places are closed",
             at(c.where, "place"));
      const std::string clock = geo::format_iso8601_utc(fleet.to_utc(draft.clock_min));
      if (!c.arrival_utc_s) c.arrival_utc_s = fleet.to_utc(draft.clock_min);
      if (map.to_core(*c.arrival_utc_s) < draft.clock_min)
        fail(ErrorCode::invalid_value,
             "the fleet's clock is at " + clock + " already: a closure cannot arrive before it",
             at(c.where, "arrival"));
      if (map.to_core(c.to_utc_s) <= draft.clock_min)
        fail(ErrorCode::invalid_value, "the closure ends before the fleet's clock (" + clock + ")",
             at(c.where, "to"));
      if (!(c.to_utc_s > *c.arrival_utc_s))
        fail(ErrorCode::invalid_value,
             "the closure ends before it arrives (" + geo::format_iso8601_utc(*c.arrival_utc_s) +
                 "): it would change nothing",
             at(c.where, "to"));
      if (!c.id.empty()) {
        if (known_ids.count(c.id))
          fail(ErrorCode::conflict, "the map's fleet has a closure \"" + c.id + "\" already",
               at(c.where, "id"));
        if (!batch_ids.insert(c.id).second)
          fail(ErrorCode::duplicate_id, "closure id \"" + c.id + "\" twice", at(c.where, "id"));
      }
      check_days_ahead(map, draft.clock_min, config_.days_ahead, map.to_core(*c.arrival_utc_s),
                       "the closure arrives", ": it would move the clock there",
                       at(c.where, "arrival"));
      dispatch::ClosureReport report;
      report.place = *place;
      report.window = {map.to_core(c.from_utc_s), map.to_core(c.to_utc_s)};
      report.arrival_min = map.to_core(*c.arrival_utc_s);
      latest = std::max(latest, report.arrival_min);
      reports.push_back(std::move(report));
    }
    // The dispatcher takes reports in the order they arrive.
    std::vector<std::size_t> order(reports.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return reports[a].arrival_min < reports[b].arrival_min;
    });
    // Default ids: "#n", n the closure's place in the fleet's closures (by arrival), unused.
    std::size_t next = known;
    for (const std::size_t i : order) {
      if (closures[i].id.empty()) {
        do
          closures[i].id = ref_for(next++);
        while (known_ids.count(closures[i].id) || batch_ids.count(closures[i].id));
        batch_ids.insert(closures[i].id);
      } else {
        ++next;
      }
      reports[i].id = closures[i].id;
    }

    // What the core can plan with: every closure still in force at each one's arrival.
    std::vector<dispatch::ClosureReport> in_order;
    for (const std::size_t i : order)
      in_order.push_back(reports[i]);
    if (const auto problem = fleet.dispatcher->closure_problem(in_order))
      fail(ErrorCode::invalid_value,
           "closure " + in_order[problem->index].id + ": " + problem->message,
           at(closures[order[problem->index]].where, "to"));

    adopt(fleet, draft);
    std::vector<std::set<dispatch::MissionIndex>> changed(reports.size());
    ordered_json payload{{"closures", ordered_json::array()}};
    within_time_limit(fleet, "re-planning after these closures", "", [&] {
      for (const std::size_t i : order) {
        for (const dispatch::MissionIndex m : fleet.dispatcher->report_closure(reports[i]))
          changed[i].insert(m);
        payload["closures"].push_back(io::core_closure_json(reports[i]));
      }
    });
    db::FleetWrite write = write_for(fleet, draft, "closure", latest, payload.dump(), {});
    FleetOutcome outcome = commit(fleet, write);
    for (const auto& missions : changed) {
      std::vector<std::int64_t> ids;
      for (const dispatch::MissionIndex m : missions)
        ids.push_back(fleet.records.at(m).id);
      outcome.changed_by.push_back(std::move(ids));
    }
    return outcome;
  });
}

std::vector<ClosureSpec> FleetService::closures(std::int64_t map_id) const {
  maps_(map_id);
  // From the store (no replay): the log's closures, with place ids and times from the snapshot
  // (places only grow, so every logged index is in it).
  const auto info = database_.fleet(map_id);
  if (!info) return {};
  const geo::FleetGeoMap map = io::read_fleet_map_json(json::parse(info->snapshot_json).at("map"));
  std::vector<ClosureSpec> list;
  for (const db::FleetInput& input : database_.fleet_inputs(map_id)) {
    if (input.kind != "closure") continue;
    const json payload = json::parse(input.payload_json);  // kept: the loop reads into it
    for (const json& r : payload.at("closures")) {
      const dispatch::ClosureReport report = io::read_core_closure_json(r);
      ClosureSpec c;
      c.id = report.id;
      c.place = map.fleet.places.at(report.place).id;
      c.from_utc_s = map.to_utc(report.window.from_min);
      c.to_utc_s = map.to_utc(report.window.to_min);
      c.arrival_utc_s = map.to_utc(report.arrival_min);
      list.push_back(std::move(c));
    }
  }
  return list;
}

}  // namespace sunroute::api
