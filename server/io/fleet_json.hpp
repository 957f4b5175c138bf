#pragma once
// Fleet dispatch's inputs in files and JSON (docs/FLEET.md): mission files (CSV, JSON Lines) and
// mission objects in request bodies, weather reports (GeoJSON). Reading checks syntax (fields,
// types) before meaning (times, ranges), and every error names where it is: "missions.csv,
// line 4, field release" in a file, a JSON pointer ("/missions/3/release") in a request body.
// The results of a day are fleet_results.hpp's; the state the server persists fleet_snapshot.hpp's.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "geo/fleet.hpp"

namespace sunroute::io {

// Where a value is: in a request body (`pointer` is a JSON pointer to the object) or in a file
// (`file` names the file and `pointer` is "line 4" or "feature 2").
struct Where {
  std::string file;     // "" for a request body
  std::string pointer;  // "/missions/3", "line 4", "feature 2" or ""
  // The location of `field` of that object, for Error's pointer.
  std::string at(const std::string& field) const;
  // The object's own location (no field).
  std::string here() const;
};

// ---- Missions -------------------------------------------------------------------------------
// A mission object: {"id": "M1", "to": "P0250" | [lon, lat], "release": ISO 8601, "weight": 1,
// "store": "S01"}; "to" and "release" are required, "id" when `id_required`.
void check_mission_syntax(const nlohmann::json& mission, const Where& where, bool id_required);
// Reads a mission whose syntax was checked; a release without an offset is local time in
// `time_zone`. Throws Error(invalid_value) for a bad time, weight or position.
geo::MissionSpec read_mission(const nlohmann::json& mission, const Where& where,
                              const std::string& time_zone);

// The body of POST /api/v1/maps/{id}/missions: one mission object, or {"missions": [...], "now":
// ISO 8601} (when the missions become known; else their release). Read in two steps, syntax
// (check_mission_syntax for each) then meaning (read_mission, the time of `now`); throws Error
// with the JSON pointer. Ids against the map are the fleet's to check.
struct MissionsBody {
  std::vector<geo::MissionSpec> missions;
  std::optional<geo::UtcSeconds> now;
  std::string pointer_prefix;  // "/missions", or "" (one mission)
};
MissionsBody read_missions_body(const nlohmann::json& body, const std::string& time_zone);

// A mission file by its extension: .csv (a header row; columns id, to, lon, lat, release,
// weight, store), .jsonl or .ndjson (one mission object per line), .json (an array of mission
// objects, or {"missions": [...]}). Ids are required and unique. Throws Error(io_error)
// when it cannot be read, invalid_data naming file, line and field otherwise.
std::vector<geo::MissionSpec> read_mission_file(const std::string& path,
                                                const std::string& time_zone);
// The same, from text already read, with `name` for messages (a file name with its extension).
std::vector<geo::MissionSpec> read_missions(const std::string& text, const std::string& name,
                                            const std::string& time_zone);
// A mission file's bytes: CSV with a header, or JSON Lines; times in local time with the
// offset.
std::string write_missions_csv(const std::vector<geo::MissionSpec>& missions,
                               const std::string& time_zone);
std::string write_missions_jsonl(const std::vector<geo::MissionSpec>& missions,
                                 const std::string& time_zone);

// ---- Weather --------------------------------------------------------------------------------
// A GeoJSON Feature or FeatureCollection of Polygons or MultiPolygons (lon, lat) whose properties
// are kind (cloud, rain or wind), from, to (ISO 8601), optionally arrival (ISO 8601; without it
// the area's arrival is left empty for the caller to fill), factor (cloud only, in [0, 1],
// required for it) and id (else "W1", "W2", ... by position, with id_given false: a server
// numbers those across its requests). Syntax first, then meaning.
std::vector<geo::WeatherArea> read_weather(const nlohmann::json& document, const Where& where,
                                           const std::string& time_zone);
std::vector<geo::WeatherArea> read_weather_file(const std::string& path,
                                                const std::string& time_zone);
nlohmann::ordered_json weather_json(const geo::WeatherArea& area);  // a GeoJSON Feature

}  // namespace sunroute::io
