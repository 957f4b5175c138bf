#include "server/io/fleet_json.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "server/io/instance_json.hpp"

namespace sunroute::io {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::uintmax_t kMaxFileBytes = 100 * 1024 * 1024;  // as for GIS files

// Errors in a file are invalid_data (as GIS files'), in a request body by the two steps' codes.
ErrorCode syntax_code(const Where& where, ErrorCode code) {
  return where.file.empty() ? code : ErrorCode::invalid_data;
}
ErrorCode meaning_code(const Where& where) {
  return where.file.empty() ? ErrorCode::invalid_value : ErrorCode::invalid_data;
}

std::string lower(std::string text) {
  for (char& c : text)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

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

// The shortest text that reads back as the same double.
std::string shortest(double value) {
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  return error == std::errc() ? std::string(text, end) : std::to_string(value);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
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

std::string read_text(const std::string& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) fail(ErrorCode::io_error, "cannot read \"" + path + "\": " + error.message(), path);
  if (size > kMaxFileBytes)
    fail(ErrorCode::too_big, "\"" + path + "\" is larger than 100 MiB", path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) fail(ErrorCode::io_error, "cannot read \"" + path + "\"", path);
  return text.str();
}

geo::UtcSeconds parse_time(const std::string& text, const std::string& time_zone,
                           const Where& where, const std::string& field) {
  try {
    const geo::UtcSeconds time = geo::parse_iso8601(text, time_zone);
    constexpr double kLatest = 4102444800;  // 2100-01-01T00:00:00Z, as for routes
    if (!(time >= 0 && time < kLatest))
      fail(meaning_code(where), "\"" + field + "\" must be from 1970 to 2099", where.at(field));
    return time;
  } catch (const geo::GeoError& error) {
    fail(meaning_code(where), error.what(), where.at(field));
  }
}

geo::LonLat position(double lon, double lat, const Where& where, const std::string& field) {
  if (!std::isfinite(lon) || !std::isfinite(lat) || std::abs(lon) > 180 || std::abs(lat) > 90)
    fail(meaning_code(where), "[lon, lat] must be a position on Earth", where.at(field));
  return {lon, lat};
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

// ---- Weather ----

const std::set<std::string> kWeatherProperties{"id", "kind", "from", "to", "arrival", "factor"};

void check_ring_syntax(const json& ring, const std::string& pointer, const Where& where) {
  if (!ring.is_array())
    fail(syntax_code(where, ErrorCode::wrong_type), "a ring is an array of positions", pointer);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const json& p = ring[i];
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      fail(syntax_code(where, ErrorCode::wrong_type), "a position is [lon, lat]",
           pointer + "/" + std::to_string(i));
  }
}

void check_geometry_syntax(const json& geometry, const std::string& pointer, const Where& where) {
  if (!geometry.is_object() || !geometry.contains("type") || !geometry["type"].is_string() ||
      !geometry.contains("coordinates"))
    fail(syntax_code(where, ErrorCode::wrong_type),
         "the geometry is a GeoJSON Polygon or MultiPolygon", pointer);
  const std::string type = geometry["type"];
  const json& coordinates = geometry["coordinates"];
  auto polygon = [&](const json& rings, const std::string& at) {
    if (!rings.is_array() || rings.empty())
      fail(syntax_code(where, ErrorCode::wrong_type), "a polygon is an array of rings", at);
    for (std::size_t r = 0; r < rings.size(); ++r)
      check_ring_syntax(rings[r], at + "/" + std::to_string(r), where);
  };
  if (type == "Polygon") {
    polygon(coordinates, pointer + "/coordinates");
  } else if (type == "MultiPolygon") {
    if (!coordinates.is_array() || coordinates.empty())
      fail(syntax_code(where, ErrorCode::wrong_type), "a MultiPolygon is an array of polygons",
           pointer + "/coordinates");
    for (std::size_t k = 0; k < coordinates.size(); ++k)
      polygon(coordinates[k], pointer + "/coordinates/" + std::to_string(k));
  } else {
    fail(meaning_code(where), "a weather area is a Polygon or MultiPolygon, not " + type,
         pointer + "/type");
  }
}

std::vector<geo::Polygon> polygons_of(const json& geometry, const Where& where) {
  auto polygon = [&](const json& rings) {
    geo::Polygon out;
    for (const json& positions : rings) {
      geo::Ring ring;
      for (const json& p : positions)
        ring.push_back(position(p[0].get<double>(), p[1].get<double>(), where, "geometry"));
      out.rings.push_back(std::move(ring));
    }
    return out;
  };
  std::vector<geo::Polygon> out;
  const json& coordinates = geometry["coordinates"];
  if (geometry["type"] == "Polygon") {
    out.push_back(polygon(coordinates));
  } else {
    for (const json& rings : coordinates)
      out.push_back(polygon(rings));
  }
  return out;
}

// The location of a weather feature's part: a JSON pointer in a body; in a file, the feature's
// position and the property (or "geometry").
Where feature_where(const Where& where, const std::string& feature_pointer, std::size_t index,
                    bool collection) {
  if (where.file.empty()) return {"", where.pointer + feature_pointer};
  return {where.file, collection ? "feature " + std::to_string(index) : ""};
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

std::vector<geo::WeatherArea> read_weather(const json& document, const Where& where,
                                           const std::string& time_zone) {
  // Syntax: a Feature or a FeatureCollection of Features, each with a geometry and properties.
  if (!document.is_object() || !document.contains("type") || !document["type"].is_string())
    fail(syntax_code(where, ErrorCode::wrong_type),
         "a weather report is a GeoJSON Feature or FeatureCollection", where.here());
  const bool collection = document["type"] == "FeatureCollection";
  if (!collection && document["type"] != "Feature")
    fail(syntax_code(where, ErrorCode::wrong_type),
         "a weather report is a GeoJSON Feature or FeatureCollection", where.at("type"));
  std::vector<std::pair<const json*, std::string>> features;  // (feature, its pointer)
  if (collection) {
    if (!document.contains("features") || !document["features"].is_array())
      fail(syntax_code(where, ErrorCode::missing_field), "a FeatureCollection has \"features\"",
           where.at("features"));
    for (std::size_t i = 0; i < document["features"].size(); ++i)
      features.emplace_back(&document["features"][i], "/features/" + std::to_string(i));
    if (features.empty())
      fail(meaning_code(where), "the collection has no feature", where.at("features"));
  } else {
    features.emplace_back(&document, "");
  }
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& feature = *features[i].first;
    const Where at = feature_where(where, features[i].second, i, collection);
    if (!feature.is_object() || feature.value("type", "") != "Feature")
      fail(syntax_code(where, ErrorCode::wrong_type), "each feature is a GeoJSON Feature",
           at.here());
    if (!feature.contains("geometry"))
      fail(syntax_code(where, ErrorCode::missing_field), "the feature has no geometry",
           at.at("geometry"));
    check_geometry_syntax(feature["geometry"], at.at("geometry"), where);
    if (!feature.contains("properties") || !feature["properties"].is_object())
      fail(syntax_code(where, ErrorCode::missing_field),
           "the feature needs properties: kind, from, to", at.at("properties"));
    const json& properties = feature["properties"];
    const Where property = where.file.empty() ? Where{"", at.pointer + "/properties"} : at;
    for (const auto& [key, value] : properties.items())
      if (!kWeatherProperties.count(key))
        fail(syntax_code(where, ErrorCode::unknown_field),
             "unknown property \"" + key + "\" (id, kind, from, to, arrival, factor)",
             property.at(key));
    for (const char* required : {"kind", "from", "to"})
      if (!properties.contains(required))
        fail(syntax_code(where, ErrorCode::missing_field),
             std::string("\"") + required + "\" is required", property.at(required));
    for (const char* text : {"id", "kind", "from", "to", "arrival"})
      if (properties.contains(text) && !properties[text].is_string())
        fail(syntax_code(where, ErrorCode::wrong_type), std::string("\"") + text + "\" is a string",
             property.at(text));
    if (properties.contains("factor") && !properties["factor"].is_number())
      fail(syntax_code(where, ErrorCode::wrong_type), "\"factor\" is a number",
           property.at("factor"));
  }
  // Meaning.
  std::vector<geo::WeatherArea> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& feature = *features[i].first;
    const Where at = feature_where(where, features[i].second, i, collection);
    const json& properties = feature["properties"];
    const Where property = where.file.empty() ? Where{"", at.pointer + "/properties"} : at;
    geo::WeatherArea area;
    area.where = at.here().empty() ? "the report" : at.here();
    area.id_given = properties.contains("id");
    area.id = properties.value("id", "W" + std::to_string(i + 1));
    if (!ids.insert(area.id).second)
      fail(meaning_code(where), "report id \"" + area.id + "\" twice", property.at("id"));
    const std::string kind = properties["kind"];
    const auto parsed = dispatch::weather_kind_from_string(kind);
    if (!parsed)
      fail(meaning_code(where), "\"kind\" is cloud, rain or wind, not \"" + kind + "\"",
           property.at("kind"));
    area.kind = *parsed;
    area.from = parse_time(properties["from"], time_zone, property, "from");
    area.to = parse_time(properties["to"], time_zone, property, "to");
    if (!(area.to > area.from))
      fail(meaning_code(where), "the window must end after it starts", property.at("to"));
    if (properties.contains("arrival")) {
      area.arrival = parse_time(properties["arrival"], time_zone, property, "arrival");
      if (*area.arrival > area.to)
        fail(meaning_code(where), "a report cannot arrive after its window ends",
             property.at("arrival"));
    }
    if (area.kind == dispatch::WeatherKind::cloud) {
      if (!properties.contains("factor"))
        fail(meaning_code(where),
             "a cloud report needs \"factor\": the charging rate's factor in [0, 1]",
             property.at("factor"));
      area.factor = properties["factor"].get<double>();
      if (!(area.factor >= 0 && area.factor <= 1))
        fail(meaning_code(where), "\"factor\" is in [0, 1]", property.at("factor"));
    } else if (properties.contains("factor")) {
      fail(meaning_code(where),
           "\"factor\" is for cloud reports only (rain and wind forbid flying)",
           property.at("factor"));
    }
    area.polygons = polygons_of(feature["geometry"], at);
    out.push_back(std::move(area));
  }
  return out;
}

std::vector<geo::WeatherArea> read_weather_file(const std::string& path,
                                                const std::string& time_zone) {
  const std::string name = std::filesystem::path(path).filename().string();
  json document;
  try {
    document = parse_json(read_text(path));
  } catch (const Error& error) {
    if (error.code() != ErrorCode::invalid_json) throw;
    fail(ErrorCode::invalid_data, error.what(), name);
  }
  return read_weather(document, {name, ""}, time_zone);
}

ordered_json weather_json(const geo::WeatherArea& area) {
  ordered_json coordinates = ordered_json::array();
  for (const geo::Polygon& polygon : area.polygons) {
    ordered_json rings = ordered_json::array();
    for (const geo::Ring& ring : polygon.rings) {
      ordered_json positions = ordered_json::array();
      for (const geo::LonLat& p : ring)
        positions.push_back({p.lon, p.lat});
      rings.push_back(positions);
    }
    coordinates.push_back(rings);
  }
  ordered_json properties{{"id", area.id},
                          {"kind", dispatch::to_string(area.kind)},
                          {"from", geo::format_iso8601_utc(area.from)},
                          {"to", geo::format_iso8601_utc(area.to)},
                          {"arrival", geo::format_iso8601_utc(area.arrival.value_or(area.from))}};
  if (area.kind == dispatch::WeatherKind::cloud) properties["factor"] = area.factor;
  return {{"type", "Feature"},
          {"properties", properties},
          {"geometry", {{"type", "MultiPolygon"}, {"coordinates", coordinates}}}};
}

// ---- Results ----

ordered_json mission_row_json(const geo::FleetGeoMap& map, const dispatch::MissionResult& row,
                              const std::vector<std::string>& uav_ids) {
  auto time = [&map](Minutes t) { return geo::format_iso8601_utc(map.to_utc(t)); };
  ordered_json out{{"id", row.id}, {"status", dispatch::to_string(row.status)}};
  if (row.status != dispatch::MissionStatus::planned) {
    out["reason"] = row.reason;
    out["release"] = time(row.release_min);
    ordered_json reroutes = ordered_json::array();
    for (const dispatch::Reroute& r : row.reroutes)
      reroutes.push_back({{"at", time(r.at_min)},
                          {"reason", dispatch::to_string(r.reason)},
                          {"detail", r.detail}});
    out["reroutes"] = reroutes;
    return out;
  }
  const PlaceIndex destination = row.outbound.back().place;
  out["destination"] = map.id(destination);
  out["store"] = map.store_ids.at(row.store);
  out["uav"] = row.uav < uav_ids.size() ? uav_ids[row.uav] : std::to_string(row.uav);
  out["release"] = time(row.release_min);
  out["departure"] = time(row.departure_min);
  out["delivery"] = time(row.delivery_min);
  out["return"] = time(row.return_min);
  out["waiting_min"] = row.waiting_min;
  out["mission_min"] = row.mission_min;
  out["delivery_min"] = row.delivery_time_min();
  out["charge_min"] = row.charge_min;
  out["delay_days"] = row.delay_days;
  out["rank"] = row.rank;
  ordered_json reroutes = ordered_json::array();
  for (const dispatch::Reroute& r : row.reroutes)
    reroutes.push_back({{"at", time(r.at_min)},
                        {"reason", dispatch::to_string(r.reason)},
                        {"detail", r.detail},
                        {"from_place", map.id(r.from_place)},
                        {"from", time(r.from_min)},
                        {"from_energy", r.from_energy},
                        {"outbound", r.outbound}});
  out["reroutes"] = reroutes;
  auto stops = [&](const std::vector<Stop>& list) {
    ordered_json out_stops = ordered_json::array();
    for (const Stop& s : list) {
      const geo::LonLat at = map.positions[s.place];
      out_stops.push_back({{"place", map.id(s.place)},
                           {"position", {at.lon, at.lat}},
                           {"arrive", time(s.arrive_min)},
                           {"depart", time(s.depart_min)},
                           {"arrive_min", s.arrive_min},
                           {"depart_min", s.depart_min},
                           {"charge_min", s.charge_min},
                           {"wait_min", s.wait_min},
                           {"energy_in", s.energy_in},
                           {"energy_out", s.energy_out}});
    }
    return out_stops;
  };
  out["outbound"] = stops(row.outbound);
  out["inbound"] = stops(row.inbound);
  return out;
}

std::string mission_rows_csv(const geo::FleetGeoMap& map,
                             const std::vector<dispatch::MissionResult>& rows,
                             const std::vector<std::string>& uav_ids) {
  std::string out =
      "id,status,destination,store,uav,release,departure,delivery,return,waiting_min,"
      "mission_min,delivery_min,charge_min,delay_days,reroutes,reroute_reasons,stops,reason\n";
  auto time = [&map](Minutes t) { return geo::format_iso8601_utc(map.to_utc(t)); };
  for (const dispatch::MissionResult& row : rows) {
    std::string reasons;
    for (const dispatch::Reroute& r : row.reroutes)
      reasons += (reasons.empty() ? "" : ";") + std::string(dispatch::to_string(r.reason));
    const bool planned = row.status == dispatch::MissionStatus::planned;
    out += csv_field(row.id) + "," + std::string(dispatch::to_string(row.status)) + ",";
    if (planned) {
      out += csv_field(map.id(row.outbound.back().place)) + "," +
             csv_field(map.store_ids.at(row.store)) + "," +
             csv_field(row.uav < uav_ids.size() ? uav_ids[row.uav] : std::to_string(row.uav)) +
             "," + time(row.release_min) + "," + time(row.departure_min) + "," +
             time(row.delivery_min) + "," + time(row.return_min) + "," + shortest(row.waiting_min) +
             "," + shortest(row.mission_min) + "," + shortest(row.delivery_time_min()) + "," +
             shortest(row.charge_min) + "," + std::to_string(row.delay_days) + ",";
    } else {
      out += ",,," + time(row.release_min) + ",,,,,,,,,";
    }
    std::string path;
    if (planned) {
      for (const Stop& s : row.outbound)
        path += (path.empty() ? "" : " ") + map.id(s.place);
      for (std::size_t k = 1; k < row.inbound.size(); ++k)
        path += " " + map.id(row.inbound[k].place);
    }
    out += std::to_string(row.reroutes.size()) + "," + csv_field(reasons) + "," + csv_field(path) +
           "," + csv_field(row.reason) + "\n";
  }
  return out;
}

ordered_json totals_json(const geo::FleetGeoMap& map, const dispatch::Totals& totals) {
  ordered_json occupancy = ordered_json::object();
  for (std::size_t p = 0; p < totals.max_occupancy.size() && p < map.fleet.places.size(); ++p)
    if (totals.max_occupancy[p] > 0)
      occupancy[map.id(static_cast<PlaceIndex>(p))] = totals.max_occupancy[p];
  return {{"missions", totals.missions},
          {"planned", totals.planned},
          {"undeliverable", totals.undeliverable},
          {"delayed", totals.delayed},
          {"reroutes", totals.reroutes},
          {"repair_rounds", totals.repair_rounds},
          {"total_mission_min", totals.total_mission_min},
          {"mean_delivery_min", totals.mean_delivery_min},
          {"p95_delivery_min", totals.p95_delivery_min},
          {"total_charge_min", totals.total_charge_min},
          {"total_waiting_min", totals.total_waiting_min},
          {"uav_utilisation", totals.uav_utilisation},
          {"max_occupancy", occupancy}};
}

// ---- The fleet's own state ----

ordered_json settings_json(const dispatch::RoutingSettings& s) {
  ordered_json out{
      {"uav",
       {{"max_range_km", s.uav.max_range_km},
        {"max_flight_min", s.uav.max_flight_min},
        {"full_charge_min", s.uav.full_charge_min},
        {"reserve", s.uav.reserve}}},
      {"charging_model", s.charging_model},
      {"night_flight", s.night_flight},
      {"time_step_min", s.time_step_min},
      {"budget",
       {{"max_expansions", s.budget.max_expansions}, {"time_limit_ms", s.budget.time_limit_ms}}},
      {"heuristic",
       {{"gamma1", s.heuristic.gamma1},
        {"nop_max", s.heuristic.nop_max},
        {"max_paths", s.heuristic.max_paths}}},
      {"planner", dispatch::to_string(s.planner)},
      {"algorithm", s.algorithm},
      {"emergency_algorithm", s.emergency_algorithm},
      {"emergency_nop_max", s.emergency_nop_max},
      {"tau1", s.tau1},
      {"max_repair_rounds", s.max_repair_rounds},
      {"max_delay_days", s.max_delay_days},
      {"horizon_km", s.horizon_km},
      {"threads", s.threads},
      {"slot_margin_min", s.slot_margin_min}};
  if (s.site)
    out["site"] = {{"latitude_deg", s.site->latitude_deg},
                   {"longitude_deg", s.site->longitude_deg},
                   {"origin_utc_min", s.site->origin_utc_min},
                   {"utc_offset_min", s.site->utc_offset_min}};
  return out;
}

dispatch::RoutingSettings read_settings_json(const json& j) {
  dispatch::RoutingSettings s;
  const json& uav = j.at("uav");
  s.uav.max_range_km = uav.at("max_range_km");
  s.uav.max_flight_min = uav.at("max_flight_min");
  s.uav.full_charge_min = uav.at("full_charge_min");
  s.uav.reserve = uav.at("reserve");
  s.charging_model = j.at("charging_model");
  s.night_flight = j.at("night_flight");
  s.time_step_min = j.at("time_step_min");
  s.budget.max_expansions = j.at("budget").at("max_expansions");
  s.budget.time_limit_ms = j.at("budget").at("time_limit_ms");
  s.heuristic.gamma1 = j.at("heuristic").at("gamma1");
  s.heuristic.nop_max = j.at("heuristic").at("nop_max");
  s.heuristic.max_paths = j.at("heuristic").at("max_paths");
  s.planner = dispatch::planner_from_string(j.at("planner").get<std::string>())
                  .value_or(dispatch::Planner::prioritized);
  s.algorithm = j.at("algorithm");
  s.emergency_algorithm = j.at("emergency_algorithm");
  s.emergency_nop_max = j.at("emergency_nop_max");
  s.tau1 = j.at("tau1");
  s.max_repair_rounds = j.at("max_repair_rounds");
  s.max_delay_days = j.at("max_delay_days");
  s.horizon_km = j.at("horizon_km");
  s.threads = j.at("threads");
  s.slot_margin_min = j.at("slot_margin_min");
  if (j.contains("site")) {
    const json& site = j["site"];
    s.site = SolarSite{site.at("latitude_deg"), site.at("longitude_deg"), site.at("origin_utc_min"),
                       site.at("utc_offset_min")};
  }
  return s;
}

ordered_json settings_summary_json(const dispatch::RoutingSettings& s,
                                   dispatch::Lookahead lookahead) {
  return {{"planner", dispatch::to_string(s.planner)},
          {"charging_model", s.charging_model},
          {"algorithm", s.algorithm},
          {"emergency_algorithm", s.emergency_algorithm},
          {"emergency_nop_max", s.emergency_nop_max},
          {"lookahead", lookahead == dispatch::Lookahead::day ? "day" : "release"},
          {"time_step_min", s.time_step_min},
          {"horizon_km", s.horizon_km},
          {"reserve", s.uav.reserve},
          {"night_flight", s.night_flight},
          {"tau1", s.tau1},
          {"max_delay_days", s.max_delay_days},
          {"threads", s.threads}};
}

ordered_json fleet_map_json(const geo::FleetGeoMap& map) {
  ordered_json places = ordered_json::array();
  for (std::size_t p = 0; p < map.fleet.places.size(); ++p) {
    const dispatch::FleetPlace& place = map.fleet.places[p];
    ordered_json closed = ordered_json::array();
    for (const TimeWindow& w : place.closed)
      closed.push_back({w.from_min, w.to_min});
    places.push_back({{"id", place.id},
                      {"x_km", place.x_km},
                      {"y_km", place.y_km},
                      {"rho", place.rho},
                      {"capacity", place.capacity},
                      {"closed", closed},
                      {"destination_only", place.destination_only},
                      {"lon", map.positions[p].lon},
                      {"lat", map.positions[p].lat},
                      {"store", static_cast<bool>(map.is_store[p])},
                      {"point", static_cast<bool>(map.is_point[p])},
                      {"region", map.fleet.region[p]}});
  }
  ordered_json stores = ordered_json::array();
  for (std::size_t s = 0; s < map.fleet.stores.size(); ++s)
    stores.push_back({{"id", map.store_ids[s]},
                      {"place", map.fleet.stores[s].place},
                      {"uavs", map.fleet.stores[s].uavs}});
  return {{"places", places},
          {"stores", stores},
          {"map_places", map.map_places},
          {"clock",
           {{"origin", map.clock.origin},
            {"utc_offset_min", map.clock.utc_offset_min},
            {"start_min", map.clock.start_min}}},
          {"time_zone", map.time_zone},
          {"epsg", map.epsg},
          {"frame_centre", {map.frame_centre.lon, map.frame_centre.lat}},
          {"warnings", map.warnings}};
}

geo::FleetGeoMap read_fleet_map_json(const json& j) {
  geo::FleetGeoMap map;
  for (const json& p : j.at("places")) {
    dispatch::FleetPlace place;
    place.id = p.at("id");
    place.x_km = p.at("x_km");
    place.y_km = p.at("y_km");
    place.rho = p.at("rho");
    place.capacity = p.at("capacity");
    for (const json& w : p.at("closed"))
      place.closed.push_back({w.at(0).get<double>(), w.at(1).get<double>()});
    // Fleets stored before delivery points were kept to their own missions: open to every route.
    place.destination_only = p.value("destination_only", false);
    map.index.emplace(place.id, static_cast<PlaceIndex>(map.fleet.places.size()));
    map.fleet.places.push_back(std::move(place));
    map.positions.push_back({p.at("lon"), p.at("lat")});
    map.is_store.push_back(p.at("store").get<bool>());
    map.is_point.push_back(p.at("point").get<bool>());
    map.fleet.region.push_back(p.at("region"));
  }
  for (const json& s : j.at("stores")) {
    map.store_ids.push_back(s.at("id"));
    map.fleet.stores.push_back({s.at("place"), s.at("uavs")});
  }
  map.map_places = j.at("map_places");
  map.clock.origin = j.at("clock").at("origin");
  map.clock.utc_offset_min = j.at("clock").at("utc_offset_min");
  map.clock.start_min = j.at("clock").at("start_min");
  map.time_zone = j.at("time_zone");
  map.epsg = j.at("epsg");
  map.frame_centre = {j.at("frame_centre").at(0), j.at("frame_centre").at(1)};
  map.warnings = j.at("warnings").get<std::vector<std::string>>();
  return map;
}

ordered_json core_mission_json(const dispatch::Mission& m) {
  ordered_json out{{"id", m.id},
                   {"destination", m.destination},
                   {"release_min", m.release_min},
                   {"weight", m.weight}};
  if (m.store) out["store"] = *m.store;
  return out;
}

dispatch::Mission read_core_mission_json(const json& j) {
  dispatch::Mission m;
  m.id = j.at("id");
  m.destination = j.at("destination");
  m.release_min = j.at("release_min");
  m.weight = j.at("weight");
  if (j.contains("store")) m.store = j["store"].get<dispatch::StoreIndex>();
  return m;
}

ordered_json core_weather_json(const dispatch::WeatherReport& r) {
  ordered_json ring = ordered_json::array();
  for (const auto& [x, y] : r.ring)
    ring.push_back({x, y});
  return {{"id", r.id},         {"kind", dispatch::to_string(r.kind)},
          {"ring", ring},       {"window", {r.window.from_min, r.window.to_min}},
          {"factor", r.factor}, {"arrival_min", r.arrival_min}};
}

dispatch::WeatherReport read_core_weather_json(const json& j) {
  dispatch::WeatherReport r;
  r.id = j.at("id");
  r.kind = dispatch::weather_kind_from_string(j.at("kind").get<std::string>())
               .value_or(dispatch::WeatherKind::rain);
  for (const json& p : j.at("ring"))
    r.ring.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  r.window = {j.at("window").at(0).get<double>(), j.at("window").at(1).get<double>()};
  r.factor = j.at("factor");
  r.arrival_min = j.at("arrival_min");
  return r;
}

ordered_json core_closure_json(const dispatch::ClosureReport& r) {
  return {{"id", r.id},
          {"place", r.place},
          {"window", {r.window.from_min, r.window.to_min}},
          {"arrival_min", r.arrival_min}};
}

dispatch::ClosureReport read_core_closure_json(const json& j) {
  dispatch::ClosureReport r;
  r.id = j.at("id");
  r.place = j.at("place");
  r.window = {j.at("window").at(0).get<double>(), j.at("window").at(1).get<double>()};
  r.arrival_min = j.at("arrival_min");
  return r;
}

}  // namespace sunroute::io
