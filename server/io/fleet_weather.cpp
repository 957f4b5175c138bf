#include "server/io/fleet_json.hpp"

#include <filesystem>
#include <set>
#include <utility>

#include "geo/clock.hpp"
#include "server/io/fleet_support.hpp"
#include "server/io/instance_json.hpp"

// The weather reports of fleet_json.hpp: GeoJSON Features of Polygons and MultiPolygons.
namespace sunroute::io {
namespace {

using namespace detail;
using nlohmann::json;
using nlohmann::ordered_json;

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
    if (!feature.is_object() || !feature.contains("type") || feature["type"] != "Feature")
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

}  // namespace sunroute::io
