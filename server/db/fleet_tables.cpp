// The fleet's part of the store: fleets with their input logs, UAVs, missions with
// their history, reservations, weather reports and simulations. docs/STORE.md.
#include <map>

#include "server/db/database.hpp"
#include "server/db/database_impl.hpp"
#include "server/db/wkb.hpp"

namespace sunroute::db {
namespace {

std::optional<double> real_or_null(const Statement& row, int column) {
  if (row.is_null(column)) return std::nullopt;
  return row.real(column);
}

// The columns of MissionRecord, in mission_of's order.
constexpr const char* kSelectMission =
    "SELECT m.id, m.mission_index, m.client_ref, m.dest_place_id, m.dest_lon, m.dest_lat,"
    " m.release_utc_s, m.weight, m.fixed_store_id, m.status, m.store_id, u.uav_index, u.name,"
    " m.departure_utc_s, m.delivery_utc_s, m.return_utc_s, m.plan_json, m.created_utc_s,"
    " m.updated_utc_s, m.map_id"
    " FROM missions m LEFT JOIN uavs u ON u.id = m.uav_id";

MissionRecord mission_of(const Statement& row) {
  MissionRecord m;
  m.id = row.int64(0);
  m.mission_index = row.int64(1);
  m.client_ref = row.text(2);
  m.dest_place_id = row.text(3);
  if (!row.is_null(4)) m.dest_point = geo::LonLat{row.real(4), row.real(5)};
  m.release_utc_s = row.real(6);
  m.weight = row.real(7);
  m.fixed_store_id = row.text(8);
  m.status = row.text(9);
  m.store_id = row.text(10);
  if (!row.is_null(11)) m.uav_index = row.int64(11);
  m.uav_name = row.text(12);
  m.departure_utc_s = real_or_null(row, 13);
  m.delivery_utc_s = real_or_null(row, 14);
  m.return_utc_s = real_or_null(row, 15);
  m.plan_json = row.text(16);
  m.created_utc_s = row.int64(17);
  m.updated_utc_s = row.int64(18);
  return m;
}

constexpr const char* kSelectSimulation =
    "SELECT id, map_id, state, request_json, progress_json, error, created_utc_s, started_utc_s,"
    " finished_utc_s";

SimulationRecord simulation_of(const Statement& row) {
  SimulationRecord s;
  s.id = row.int64(0);
  s.map_id = row.int64(1);
  s.state = row.text(2);
  s.request_json = row.text(3);
  s.progress_json = row.text(4);
  s.error = row.text(5);
  s.created_utc_s = row.int64(6);
  if (!row.is_null(7)) s.started_utc_s = row.int64(7);
  if (!row.is_null(8)) s.finished_utc_s = row.int64(8);
  return s;
}

}  // namespace

FleetWritten Database::write_fleet(const FleetWrite& write) {
  return impl_->write([&](Connection& c) {
    const std::int64_t map = write.map_id;
    const std::int64_t now = now_utc_s();
    {
      Statement exists = c.prepare("SELECT 1 FROM maps WHERE id = ?1");
      if (!exists.bind(1, map).step())
        throw DbError(ErrorCode::not_found, "no map " + std::to_string(map));
    }
    if (write.create_from_version) {
      c.prepare(
           "INSERT INTO fleets (map_id, map_version, snapshot_json, clock_utc_s, created_utc_s,"
           " updated_utc_s) VALUES (?1, ?2, ?3, ?4, ?5, ?5)")
          .bind_all(map, *write.create_from_version, write.snapshot_json, write.clock_utc_s, now)
          .run();
      Statement uav =
          c.prepare("INSERT INTO uavs (map_id, uav_index, store_id, name) VALUES (?1, ?2, ?3, ?4)");
      for (const UavRecord& u : write.uavs) {
        uav.bind_all(map, u.uav_index, u.store_id, u.name).run();
        uav.reset();
      }
    } else {
      c.prepare(
           "UPDATE fleets SET snapshot_json = coalesce(?2, snapshot_json), clock_utc_s = ?3,"
           " updated_utc_s = ?4 WHERE map_id = ?1")
          .bind_all(map, null_if_empty(write.snapshot_json), write.clock_utc_s, now)
          .run();
      if (c.changes() == 0)
        throw DbError(ErrorCode::not_found, "map " + std::to_string(map) + " has no fleet");
    }
    {
      Statement count = c.prepare("SELECT count(*) FROM fleet_inputs WHERE map_id = ?1");
      count.bind(1, map).step();
      if (count.int64(0) != write.expected_inputs)
        throw DbError(ErrorCode::conflict,
                      "the fleet of map " + std::to_string(map) +
                          " changed meanwhile (another writer on this database?)");
    }
    c.prepare(
         "INSERT INTO fleet_inputs (map_id, seq, kind, now_min, payload_json, received_utc_s)"
         " VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .bind_all(map, write.expected_inputs, write.input.kind, write.input.now_min,
                  write.input.payload_json, now)
        .run();
    if (!write.checkpoint_json.empty())
      c.prepare(
           "INSERT INTO fleet_checkpoints (map_id, inputs, state_json, written_utc_s)"
           " VALUES (?1, ?2, ?3, ?4) ON CONFLICT (map_id) DO UPDATE SET inputs = excluded.inputs,"
           " state_json = excluded.state_json, written_utc_s = excluded.written_utc_s")
          .bind_all(map, write.expected_inputs + 1, write.checkpoint_json, now)
          .run();

    FleetWritten written;
    std::map<std::int64_t, std::int64_t> id_of_index;
    for (const MissionRecord& m : write.missions) {
      std::optional<double> lon, lat;
      if (m.dest_point) lon = m.dest_point->lon, lat = m.dest_point->lat;
      std::int64_t id = m.id;
      if (id > 0) {  // a mission the store has: its plan changed
        c.prepare(
             "UPDATE missions SET status = ?3, store_id = ?4,"
             " uav_id = (SELECT id FROM uavs WHERE map_id = ?2 AND uav_index = ?5),"
             " departure_utc_s = ?6, delivery_utc_s = ?7, return_utc_s = ?8, plan_json = ?9,"
             " updated_utc_s = ?10 WHERE id = ?1 AND map_id = ?2 AND mission_index = ?11")
            .bind_all(id, map, m.status, null_if_empty(m.store_id), m.uav_index, m.departure_utc_s,
                      m.delivery_utc_s, m.return_utc_s, m.plan_json, now, m.mission_index)
            .run();
        if (c.changes() == 0)
          throw DbError(ErrorCode::not_found, "no mission " + std::to_string(id) +
                                                  " at that index in map " + std::to_string(map));
      } else {
        if (m.client_ref.empty())
          throw DbError(ErrorCode::invalid_value, "a mission needs a client_ref");
        c.prepare(
             "INSERT INTO missions (map_id, mission_index, client_ref, dest_place_id, dest_lon,"
             " dest_lat, release_utc_s, weight, fixed_store_id, status, store_id, uav_id,"
             " departure_utc_s, delivery_utc_s, return_utc_s, plan_json, created_utc_s,"
             " updated_utc_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11,"
             " (SELECT id FROM uavs WHERE map_id = ?1 AND uav_index = ?12), ?13, ?14, ?15, ?16,"
             " ?17, ?17)")
            .bind_all(map, m.mission_index, m.client_ref, null_if_empty(m.dest_place_id), lon, lat,
                      m.release_utc_s, m.weight, null_if_empty(m.fixed_store_id), m.status,
                      null_if_empty(m.store_id), m.uav_index, m.departure_utc_s, m.delivery_utc_s,
                      m.return_utc_s, m.plan_json, now)
            .run();
        id = c.last_insert_rowid();
      }
      written.mission_ids.push_back(id);
      id_of_index[m.mission_index] = id;
    }
    auto mission_id = [&](std::int64_t index) {
      const auto known = id_of_index.find(index);
      if (known != id_of_index.end()) return known->second;
      Statement find =
          c.prepare("SELECT id FROM missions WHERE map_id = ?1 AND mission_index = ?2");
      if (!find.bind_all(map, index).step())
        throw DbError(ErrorCode::invalid_value,
                      "no mission with index " + std::to_string(index) + " in the fleet");
      return id_of_index[index] = find.int64(0);
    };
    {
      for (const MissionEvent& e : write.events) {
        const std::int64_t id = mission_id(e.mission_index);
        Statement event = c.prepare(
            "INSERT INTO mission_events (mission_id, seq, at_utc_s, kind, reason, detail,"
            " plan_json) VALUES (?1, (SELECT coalesce(max(seq), -1) + 1 FROM mission_events"
            " WHERE mission_id = ?1), ?2, ?3, ?4, ?5, ?6)");
        event.bind_all(id, e.at_utc_s, e.kind, e.reason, e.detail, null_if_empty(e.plan_json))
            .run();
      }
    }
    for (const std::int64_t index : write.replace_reservations_of) {
      const std::int64_t id = mission_id(index);
      c.prepare("DELETE FROM reservations WHERE mission_id = ?1").bind(1, id).run();
    }
    {
      for (const ReservationRecord& r : write.reservations) {
        const std::int64_t id = mission_id(r.mission_index);
        Statement insert = c.prepare(
            "INSERT INTO reservations (map_id, place_id, mission_id, uav_id, from_utc_s,"
            " to_utc_s) VALUES (?1, ?2, ?3, (SELECT id FROM uavs WHERE map_id = ?1 AND"
            " uav_index = ?4), ?5, ?6)");
        insert.bind_all(map, r.place_id, id, r.uav_index, r.from_utc_s, r.to_utc_s).run();
      }
    }
    for (const WeatherRecord& w : write.weather) {
      std::string changed = "[";
      for (std::size_t i = 0; i < w.changed_mission_indices.size(); ++i)
        changed += (i ? "," : "") + std::to_string(mission_id(w.changed_mission_indices[i]));
      changed += "]";
      Statement insert = c.prepare(
          "INSERT INTO weather_reports (map_id, client_ref, kind, charging_factor, from_utc_s,"
          " to_utc_s, arrival_utc_s, area_wkb, changed_json, received_utc_s)"
          " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
      insert
          .bind_all(map, w.client_ref, w.kind, w.factor, w.from_utc_s, w.to_utc_s, w.arrival_utc_s,
                    encode_wkb(w.area), changed, now)
          .run();
      written.weather_ids.push_back(c.last_insert_rowid());
    }
    return written;
  });
}

std::optional<FleetInfo> Database::fleet(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) -> std::optional<FleetInfo> {
    Statement row = c.prepare(
        "SELECT map_id, map_version, snapshot_json, clock_utc_s,"
        " (SELECT count(*) FROM fleet_inputs i WHERE i.map_id = fleets.map_id)"
        " FROM fleets WHERE map_id = ?1");
    if (!row.bind(1, map_id).step()) return std::nullopt;
    return FleetInfo{row.int64(0), row.int64(1), row.text(2), row.real(3), row.int64(4)};
  });
}

std::vector<FleetInput> Database::fleet_inputs(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) {
    std::vector<FleetInput> inputs;
    Statement rows = c.prepare(
        "SELECT seq, kind, now_min, payload_json FROM fleet_inputs WHERE map_id = ?1"
        " ORDER BY seq");
    rows.bind(1, map_id);
    while (rows.step())
      inputs.push_back({rows.int64(0), rows.text(1), rows.real(2), rows.text(3)});
    return inputs;
  });
}

std::optional<FleetCheckpoint> Database::fleet_checkpoint(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) -> std::optional<FleetCheckpoint> {
    Statement row = c.prepare("SELECT inputs, state_json FROM fleet_checkpoints WHERE map_id = ?1");
    if (!row.bind(1, map_id).step()) return std::nullopt;
    return FleetCheckpoint{row.int64(0), row.text(1)};
  });
}

std::vector<UavRecord> Database::fleet_uavs(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) {
    std::vector<UavRecord> uavs;
    Statement rows = c.prepare(
        "SELECT id, uav_index, store_id, name FROM uavs WHERE map_id = ?1 ORDER BY uav_index");
    rows.bind(1, map_id);
    while (rows.step())
      uavs.push_back({rows.int64(0), rows.int64(1), rows.text(2), rows.text(3)});
    return uavs;
  });
}

std::optional<StoredMission> Database::load_mission(std::int64_t id) const {
  return impl_->read([id](Connection& c) -> std::optional<StoredMission> {
    StoredMission out;
    {
      Statement row = c.prepare(std::string(kSelectMission) + " WHERE m.id = ?1");
      if (!row.bind(1, id).step()) return std::nullopt;
      out.mission = mission_of(row);
      out.map_id = row.int64(19);
    }
    Statement events = c.prepare(
        "SELECT seq, at_utc_s, kind, reason, detail, plan_json FROM mission_events"
        " WHERE mission_id = ?1 ORDER BY seq");
    events.bind(1, id);
    while (events.step()) {
      MissionEvent e;
      e.mission_index = out.mission.mission_index;
      e.seq = events.int64(0);
      e.at_utc_s = events.real(1);
      e.kind = events.text(2);
      e.reason = events.text(3);
      e.detail = events.text(4);
      e.plan_json = events.text(5);
      out.history.push_back(std::move(e));
    }
    return out;
  });
}

std::vector<MissionRecord> Database::list_missions(std::int64_t map_id, std::int64_t limit,
                                                   std::int64_t offset) const {
  return impl_->read([&](Connection& c) {
    std::vector<MissionRecord> out;
    Statement rows = c.prepare(std::string(kSelectMission) +
                               " WHERE m.map_id = ?1 ORDER BY m.mission_index LIMIT ?2 OFFSET ?3");
    rows.bind_all(map_id, limit, offset);
    while (rows.step())
      out.push_back(mission_of(rows));
    return out;
  });
}

std::int64_t Database::count_missions(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) {
    Statement row = c.prepare("SELECT count(*) FROM missions WHERE map_id = ?1");
    row.bind(1, map_id).step();
    return row.int64(0);
  });
}

std::vector<MissionRecord> Database::active_missions(std::int64_t map_id, double from_utc_s,
                                                     double to_utc_s) const {
  return impl_->read([&](Connection& c) {
    std::vector<MissionRecord> out;
    Statement rows = c.prepare(std::string(kSelectMission) +
                               " WHERE m.map_id = ?1 AND m.departure_utc_s <= ?3"
                               " AND m.return_utc_s >= ?2 ORDER BY u.uav_index, m.departure_utc_s");
    rows.bind_all(map_id, from_utc_s, to_utc_s);
    while (rows.step())
      out.push_back(mission_of(rows));
    return out;
  });
}

std::vector<ReservationRecord> Database::reservations(std::int64_t map_id, double from_utc_s,
                                                      double to_utc_s) const {
  return impl_->read([&](Connection& c) {
    std::vector<ReservationRecord> out;
    Statement rows = c.prepare(
        "SELECT r.place_id, m.mission_index, u.uav_index, r.from_utc_s, r.to_utc_s, m.id,"
        " m.client_ref, u.name FROM reservations r JOIN missions m ON m.id = r.mission_id"
        " JOIN uavs u ON u.id = r.uav_id WHERE r.map_id = ?1 AND r.from_utc_s <= ?3"
        " AND r.to_utc_s >= ?2 ORDER BY r.place_id, r.from_utc_s, m.id");
    rows.bind_all(map_id, from_utc_s, to_utc_s);
    while (rows.step()) {
      ReservationRecord r;
      r.place_id = rows.text(0);
      r.mission_index = rows.int64(1);
      r.uav_index = rows.int64(2);
      r.from_utc_s = rows.real(3);
      r.to_utc_s = rows.real(4);
      r.mission_id = rows.int64(5);
      r.mission_ref = rows.text(6);
      r.uav_name = rows.text(7);
      out.push_back(std::move(r));
    }
    return out;
  });
}

std::vector<WeatherRecord> Database::weather_reports(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) {
    std::vector<WeatherRecord> out;
    Statement rows = c.prepare(
        "SELECT id, client_ref, kind, charging_factor, from_utc_s, to_utc_s, arrival_utc_s,"
        " area_wkb, changed_json, received_utc_s FROM weather_reports WHERE map_id = ?1"
        " ORDER BY id");
    rows.bind(1, map_id);
    while (rows.step()) {
      WeatherRecord w;
      w.id = rows.int64(0);
      w.client_ref = rows.text(1);
      w.kind = rows.text(2);
      w.factor = real_or_null(rows, 3);
      w.from_utc_s = rows.real(4);
      w.to_utc_s = rows.real(5);
      w.arrival_utc_s = rows.real(6);
      w.area = decode_wkb(rows.blob(7));
      w.changed_json = rows.text(8);
      w.received_utc_s = rows.int64(9);
      out.push_back(std::move(w));
    }
    return out;
  });
}

std::int64_t Database::insert_simulation(std::int64_t map_id, const std::string& request_json) {
  return impl_->write([&](Connection& c) {
    c.prepare(
         "INSERT INTO simulations (map_id, state, request_json, created_utc_s)"
         " VALUES (?1, 'queued', ?2, ?3)")
        .bind_all(map_id, request_json, now_utc_s())
        .run();
    return c.last_insert_rowid();
  });
}

void Database::update_simulation(const SimulationRecord& s) {
  impl_->write([&](Connection& c) {
    c.prepare(
         "UPDATE simulations SET state = ?2, progress_json = ?3, result_json = ?4, geojson = ?5,"
         " csv = ?6, error = ?7, started_utc_s = ?8, finished_utc_s = ?9 WHERE id = ?1")
        .bind_all(s.id, s.state, s.progress_json.empty() ? std::string("{}") : s.progress_json,
                  null_if_empty(s.result_json), null_if_empty(s.geojson), null_if_empty(s.csv),
                  null_if_empty(s.error), s.started_utc_s, s.finished_utc_s)
        .run();
    if (c.changes() == 0)
      throw DbError(ErrorCode::not_found, "no simulation " + std::to_string(s.id));
  });
}

std::optional<SimulationRecord> Database::load_simulation(std::int64_t id, bool with_result) const {
  return impl_->read([&](Connection& c) -> std::optional<SimulationRecord> {
    Statement row = c.prepare(std::string(kSelectSimulation) +
                              ", result_json, geojson, csv FROM simulations WHERE id = ?1");
    if (!row.bind(1, id).step()) return std::nullopt;
    SimulationRecord s = simulation_of(row);
    if (with_result) {
      s.result_json = row.text(9);
      s.geojson = row.text(10);
      s.csv = row.text(11);
    }
    return s;
  });
}

std::vector<SimulationRecord> Database::unfinished_simulations() const {
  return impl_->read([](Connection& c) {
    std::vector<SimulationRecord> out;
    Statement rows =
        c.prepare(std::string(kSelectSimulation) +
                  " FROM simulations WHERE state IN ('queued', 'running') ORDER BY id");
    while (rows.step())
      out.push_back(simulation_of(rows));
    return out;
  });
}

}  // namespace sunroute::db
