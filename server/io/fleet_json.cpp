#include "server/io/fleet_json.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "geo/text.hpp"
#include "server/io/fleet_support.hpp"
#include "server/io/instance_json.hpp"

namespace sunroute::io {
namespace {

using namespace detail;
using geo::lower;
using nlohmann::json;
using nlohmann::ordered_json;

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

// A number in CSV, or nothing when the text is not exactly one.
std::optional<double> number(const std::string& text) {
  const std::string t = trim(text);
  double value = 0;
  const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || error != std::errc() || end != t.data() + t.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

// RFC 4180 records: fields separated by commas, quoted fields may hold commas, quotes ("") and
// line breaks. Each record carries the line it starts on.
struct Record {
  std::size_t line = 0;
  std::vector<std::string> fields;
};
std::vector<Record> csv_records(const std::string& text, const std::string& name) {
  std::vector<Record> records;
  Record record;
  std::string field;
  bool quoted = false, any = false;
  std::size_t line = 1;
  record.line = 1;
  std::size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // a UTF-8 byte order mark
  auto end_record = [&] {
    record.fields.push_back(field);
    field.clear();
    const bool blank = record.fields.size() == 1 && trim(record.fields[0]).empty();
    if (!blank) records.push_back(std::move(record));
    record = Record{};
    any = false;
  };
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (!any) record.line = line;
    any = true;
    if (c == '"' && trim(field).empty()) {
      field.clear();
      quoted = true;
    } else if (c == ',') {
      record.fields.push_back(field);
      field.clear();
    } else if (c == '\n') {
      end_record();
      ++line;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (quoted)
    fail(ErrorCode::invalid_data, "a quoted field is not closed",
         name + ", line " + std::to_string(record.line));
  if (any) end_record();
  return records;
}

const std::set<std::string> kMissionFields{"id", "to", "release", "weight", "store"};

// The missions of a CSV file.
std::vector<geo::MissionSpec> csv_missions(const std::string& text, const std::string& name,
                                           const std::string& time_zone) {
  const std::vector<Record> records = csv_records(text, name);
  if (records.empty()) fail(ErrorCode::invalid_data, name + " is empty (expected a header)", name);
  const std::map<std::string, std::string> aliases{
      {"id", "id"},         {"to", "to"},           {"destination", "to"}, {"place", "to"},
      {"place_id", "to"},   {"lon", "lon"},         {"longitude", "lon"},  {"lat", "lat"},
      {"latitude", "lat"},  {"release", "release"}, {"weight", "weight"},  {"store", "store"},
      {"store_id", "store"}};
  std::map<std::string, std::size_t> column;
  const Record& header = records.front();
  for (std::size_t c = 0; c < header.fields.size(); ++c) {
    const std::string key = lower(trim(header.fields[c]));
    const auto alias = aliases.find(key);
    const std::string at = name + ", line " + std::to_string(header.line);
    if (alias == aliases.end())
      fail(ErrorCode::invalid_data,
           "unknown column \"" + key + "\" (id, to, lon, lat, release, weight, store)",
           at + ", field " + key);
    if (!column.emplace(alias->second, c).second)
      fail(ErrorCode::invalid_data, "column \"" + key + "\" twice", at + ", field " + key);
  }
  for (const char* required : {"id", "release"})
    if (!column.count(required))
      fail(ErrorCode::invalid_data, std::string("the header needs a column \"") + required + "\"",
           name + ", line 1");
  if (!column.count("to") && !(column.count("lon") && column.count("lat")))
    fail(ErrorCode::invalid_data,
         "the header needs a column \"to\" (a place id) or \"lon\" and \"lat\"", name + ", line 1");
  if (column.count("lon") != column.count("lat"))
    fail(ErrorCode::invalid_data, "\"lon\" and \"lat\" go together", name + ", line 1");

  std::vector<geo::MissionSpec> out;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const Record& record = records[r];
    const Where where{name, "line " + std::to_string(record.line)};
    if (record.fields.size() != header.fields.size())
      fail(ErrorCode::invalid_data,
           "the row has " + std::to_string(record.fields.size()) + " fields, the header " +
               std::to_string(header.fields.size()),
           where.here());
    auto value = [&](const char* key) -> std::string {
      const auto c = column.find(key);
      return c == column.end() ? std::string() : trim(record.fields[c->second]);
    };
    geo::MissionSpec mission;
    mission.where = where.here();
    mission.id = value("id");
    if (mission.id.empty()) fail(ErrorCode::invalid_data, "the id is empty", where.at("id"));
    mission.to = value("to");
    const std::string lon = value("lon"), lat = value("lat");
    if (mission.to.empty()) {
      if (lon.empty() || lat.empty())
        fail(ErrorCode::invalid_data,
             "give a destination: a place id in \"to\", or \"lon\" and \"lat\"", where.at("to"));
      const auto x = number(lon), y = number(lat);
      if (!x) fail(ErrorCode::invalid_data, "lon is not a number", where.at("lon"));
      if (!y) fail(ErrorCode::invalid_data, "lat is not a number", where.at("lat"));
      mission.point = position(*x, *y, where, "lon");
    } else if (!lon.empty() || !lat.empty()) {
      fail(ErrorCode::invalid_data, "give a place id in \"to\" or \"lon\" and \"lat\", not both",
           where.at("to"));
    }
    const std::string release = value("release");
    if (release.empty()) fail(ErrorCode::invalid_data, "the release is empty", where.at("release"));
    mission.release = parse_time(release, time_zone, where, "release");
    if (const std::string weight = value("weight"); !weight.empty()) {
      const auto w = number(weight);
      if (!w || !(*w > 0))
        fail(ErrorCode::invalid_data, "the weight is a number > 0", where.at("weight"));
      mission.weight = *w;
    }
    mission.store = value("store");
    out.push_back(std::move(mission));
  }
  return out;
}

void check_unique(const std::vector<geo::MissionSpec>& missions) {
  std::map<std::string, std::string> seen;
  for (const geo::MissionSpec& mission : missions) {
    const auto [at, fresh] = seen.emplace(mission.id, mission.where);
    if (!fresh)
      fail(ErrorCode::duplicate_id,
           "mission id \"" + mission.id + "\" is used twice (also " + at->second + ")",
           mission.where + ", field id");
  }
}

}  // namespace

std::string Where::at(const std::string& field) const {
  if (file.empty()) return pointer + "/" + field;
  std::string out = file;
  if (!pointer.empty()) out += ", " + pointer;
  return out + ", field " + field;
}

std::string Where::here() const {
  if (file.empty()) return pointer;
  return pointer.empty() ? file : file + ", " + pointer;
}

void check_mission_syntax(const json& mission, const Where& where, bool id_required) {
  if (!mission.is_object())
    fail(syntax_code(where, ErrorCode::wrong_type), "a mission is a JSON object", where.here());
  for (const auto& [key, value] : mission.items())
    if (!kMissionFields.count(key))
      fail(syntax_code(where, ErrorCode::unknown_field),
           "unknown field \"" + key + "\" (id, to, release, weight, store)", where.at(key));
  for (const char* required : {"to", "release"})
    if (!mission.contains(required))
      fail(syntax_code(where, ErrorCode::missing_field),
           std::string("\"") + required + "\" is required", where.at(required));
  if (id_required && !mission.contains("id"))
    fail(syntax_code(where, ErrorCode::missing_field), "\"id\" is required", where.at("id"));
  const json& to = mission["to"];
  const bool point = to.is_array() && to.size() == 2 && to[0].is_number() && to[1].is_number();
  if (!to.is_string() && !point)
    fail(syntax_code(where, ErrorCode::wrong_type), "\"to\" is a landing place id or [lon, lat]",
         where.at("to"));
  auto expect = [&](const char* key, bool (json::*is)() const, const char* what) {
    if (mission.contains(key) && !(mission[key].*is)())
      fail(syntax_code(where, ErrorCode::wrong_type),
           std::string("\"") + key + "\" must be " + what, where.at(key));
  };
  expect("id", &json::is_string, "a string");
  expect("release", &json::is_string, "an ISO 8601 string");
  expect("weight", &json::is_number, "a number");
  expect("store", &json::is_string, "a store id");
}

geo::MissionSpec read_mission(const json& mission, const Where& where,
                              const std::string& time_zone) {
  geo::MissionSpec out;
  out.where = where.here();
  out.id = mission.value("id", "");
  if (mission.contains("id") && out.id.empty())
    fail(meaning_code(where), "the id is empty", where.at("id"));
  const json& to = mission["to"];
  if (to.is_string()) {
    out.to = to.get<std::string>();
    if (out.to.empty()) fail(meaning_code(where), "\"to\" is empty", where.at("to"));
  } else {
    out.point = position(to[0].get<double>(), to[1].get<double>(), where, "to");
  }
  out.release = parse_time(mission["release"].get<std::string>(), time_zone, where, "release");
  out.weight = mission.value("weight", 1.0);
  if (!(out.weight > 0) || !std::isfinite(out.weight))
    fail(meaning_code(where), "the weight is a number > 0", where.at("weight"));
  out.store = mission.value("store", "");
  return out;
}

MissionsBody read_missions_body(const json& body, const std::string& time_zone) {
  // Step one, syntax.
  if (!body.is_object())
    fail(ErrorCode::wrong_type, "the body is a mission object or {\"missions\": [...]}");
  const bool batch = body.contains("missions");
  const auto where = [](std::size_t i) { return Where{"", "/missions/" + std::to_string(i)}; };
  if (batch) {
    for (const auto& [key, value] : body.items())
      if (key != "missions" && key != "now")
        fail(ErrorCode::unknown_field, "unknown field \"" + key + "\" (missions, now)", "/" + key);
    if (!body["missions"].is_array())
      fail(ErrorCode::wrong_type, "\"missions\" is an array", "/missions");
    if (body.contains("now") && !body["now"].is_string())
      fail(ErrorCode::wrong_type, "\"now\" is an ISO 8601 string", "/now");
    for (std::size_t i = 0; i < body["missions"].size(); ++i)
      check_mission_syntax(body["missions"][i], where(i), false);
  } else {
    check_mission_syntax(body, {"", ""}, false);
  }
  // Step two, meaning: times, positions, weights.
  MissionsBody out;
  if (!batch) {
    out.missions.push_back(read_mission(body, {"", ""}, time_zone));
    return out;
  }
  out.pointer_prefix = "/missions";
  for (std::size_t i = 0; i < body["missions"].size(); ++i)
    out.missions.push_back(read_mission(body["missions"][i], where(i), time_zone));
  if (body.contains("now")) {
    try {
      out.now = geo::parse_iso8601(body["now"].get<std::string>(), time_zone);
    } catch (const geo::GeoError& error) {
      fail(ErrorCode::invalid_value, error.what(), "/now");
    }
  }
  return out;
}

std::vector<geo::MissionSpec> read_missions(const std::string& text, const std::string& name,
                                            const std::string& time_zone) {
  const std::string extension = lower(std::filesystem::path(name).extension().string());
  std::vector<geo::MissionSpec> out;
  if (extension == ".csv") {
    out = csv_missions(text, name, time_zone);
  } else if (extension == ".jsonl" || extension == ".ndjson") {
    std::istringstream lines(text);
    std::string line;
    for (std::size_t number = 1; std::getline(lines, line); ++number) {
      if (trim(line).empty()) continue;
      const Where where{name, "line " + std::to_string(number)};
      json mission;
      try {
        mission = parse_json(line);
      } catch (const Error& error) {
        fail(ErrorCode::invalid_data, error.what(), where.here());
      }
      check_mission_syntax(mission, where, true);
      out.push_back(read_mission(mission, where, time_zone));
    }
  } else if (extension == ".json") {
    json document;
    try {
      document = parse_json(text);
    } catch (const Error& error) {
      fail(ErrorCode::invalid_data, error.what(), name);
    }
    const json* list = &document;
    std::string prefix;
    if (document.is_object() && document.contains("missions") && document.size() == 1) {
      list = &document["missions"];
      prefix = "/missions";
    }
    if (!list->is_array())
      fail(ErrorCode::invalid_data, "a .json mission file is an array of missions", name);
    for (std::size_t i = 0; i < list->size(); ++i)
      check_mission_syntax((*list)[i], {name, prefix + "/" + std::to_string(i)}, true);
    for (std::size_t i = 0; i < list->size(); ++i)
      out.push_back(read_mission((*list)[i], {name, prefix + "/" + std::to_string(i)}, time_zone));
  } else {
    fail(ErrorCode::invalid_argument,
         "a mission file is .csv, .jsonl (or .ndjson) or .json, not \"" + name + "\"", name);
  }
  check_unique(out);
  return out;
}

std::vector<geo::MissionSpec> read_mission_file(const std::string& path,
                                                const std::string& time_zone) {
  return read_missions(read_text(path), std::filesystem::path(path).filename().string(), time_zone);
}

std::string write_missions_csv(const std::vector<geo::MissionSpec>& missions,
                               const std::string& time_zone) {
  std::string out = "id,to,lon,lat,release,weight,store\n";
  for (const geo::MissionSpec& m : missions) {
    out += csv_field(m.id) + "," + csv_field(m.to) + ",";
    if (m.point)
      out += shortest(m.point->lon) + "," + shortest(m.point->lat);
    else
      out += ",";
    out += "," + geo::format_iso8601_local(m.release, time_zone) + "," + shortest(m.weight) + "," +
           csv_field(m.store) + "\n";
  }
  return out;
}

std::string write_missions_jsonl(const std::vector<geo::MissionSpec>& missions,
                                 const std::string& time_zone) {
  std::string out;
  for (const geo::MissionSpec& m : missions) {
    ordered_json line{{"id", m.id}};
    if (m.point)
      line["to"] = {m.point->lon, m.point->lat};
    else
      line["to"] = m.to;
    line["release"] = geo::format_iso8601_local(m.release, time_zone);
    line["weight"] = m.weight;
    if (!m.store.empty()) line["store"] = m.store;
    out += line.dump() + "\n";
  }
  return out;
}

}  // namespace sunroute::io
