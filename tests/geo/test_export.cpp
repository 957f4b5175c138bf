// Routes on a real map, exported in every format and read again with GDAL (geo/layers.hpp,
// geo/export.hpp, server/io/route_export.hpp), and closures left out of routing.
#include <catch2/catch.hpp>
#include <cstdio>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/charging.hpp"
#include "core/validator.hpp"
#include "geo/import.hpp"
#include "geo/layers.hpp"
#include "geo/route.hpp"
#include "server/io/route_export.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

const geo::GeoMap& city() {
  static const geo::GeoMap map = geo::import_map({sample_city("phoenix.gpkg")}, {}).map;
  return map;
}

geo::RouteRequest downtown_to(const std::string& place, const std::string& model = "static") {
  geo::RouteRequest request;
  request.from = "S01";
  request.to = place;
  request.depart = geo::parse_iso8601("2026-06-21T08:00:00", "America/Phoenix");
  request.charging_model = model;
  return request;
}

const LayerInfo& layer_named(const std::vector<LayerInfo>& layers, const std::string& name) {
  for (const auto& layer : layers)
    if (layer.name == name) return layer;
  FAIL("no layer " << name);
  throw;
}

}  // namespace

TEST_CASE("a route on the sample city replays and converts its clock to real times") {
  for (const char* model : {"static", "kaplanis", "solar-position"}) {
    INFO(model);
    const geo::RouteRequest request = downtown_to("P0250", model);
    const geo::PlannedRoute route = geo::plan_route(city(), request);
    REQUIRE(route.plan.status == Status::ok);
    const auto charging = make_charging_model(route.problem.instance);
    CHECK(validate_plan(route.problem.instance, *charging, route.plan).empty());
    // Leaving at 08:00 MST is minute 120 of the core's clock, 15:00 UTC.
    CHECK(route.plan.stops.front().depart_min == Approx(120));
    CHECK(geo::format_iso8601_utc(route.clock.to_utc(route.plan.stops.front().depart_min)) ==
          "2026-06-21T15:00:00Z");
  }
}

TEST_CASE("a route exports to every format and reads back with the right fields and counts") {
  const TempDir dir;
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute route = geo::plan_route(city(), request);
  REQUIRE(route.plan.status == Status::ok);
  const long long stops = static_cast<long long>(route.plan.stops.size());
  REQUIRE(stops >= 3);

  SECTION("GeoJSON: RFC 7946, with times as DateTime fields and the totals on the collection") {
    const std::string text =
        io::export_route(route, request, city(), io::route_format("geojson", ""), 60);
    const auto collection = nlohmann::json::parse(text);
    CHECK(collection["type"] == "FeatureCollection");
    CHECK(!collection.contains("crs"));
    CHECK(collection["totals"]["total_min"].get<double>() == Approx(route.plan.total_min));
    CHECK(collection["totals"]["depart"] == "2026-06-21T15:00:00Z");
    CHECK(collection["request"]["from"] == "S01");
    CHECK(collection["features"].size() == static_cast<std::size_t>(2 * stops - 1));
    // At most 7 decimals in any coordinate.
    for (const auto& feature : collection["features"]) {
      const std::string coordinates = feature["geometry"]["coordinates"].dump();
      CHECK(!std::regex_search(coordinates, std::regex("\\.[0-9]{8,}")));
    }
    const auto& first = collection["features"][0];
    CHECK(first["geometry"]["type"] == "LineString");
    CHECK(first["properties"]["start_time"] == "2026-06-21T15:00:00Z");
    const auto layers = read_with_gdal(dir.file("route.geojson", text));
    REQUIRE(layers.size() == 1);
    CHECK(layers[0].features == 2 * stops - 1);
    for (const char* field : {"start_time", "end_time", "arrival", "departure"})
      CHECK(layers[0].field_type(field) == "DateTime");
    CHECK(layers[0].field_type("dist_km") == "Real");
    CHECK(layers[0].field_type("charge_min") == "Real");
    CHECK_THAT(layers[0].field_type("seq"), Catch::StartsWith("Integer"));
  }
  SECTION("GeoPackage") {
    const auto layers = read_with_gdal(dir.file(
        "route.gpkg", io::export_route(route, request, city(), io::route_format("gpkg", ""), 60)));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "legs").geometry == "Line String");
    CHECK(layer_named(layers, "legs").field_type("start_time") == "DateTime");
    CHECK(layer_named(layers, "stops").features == stops);
    CHECK(layer_named(layers, "stops").field_type("energy_in") == "Real");
  }
  SECTION("KML") {
    const auto layers = read_with_gdal(dir.file(
        "route.kml", io::export_route(route, request, city(), io::route_format("kml", ""), 60)));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "stops").features == stops);
  }
  SECTION("GPX: stops as waypoints with times, legs as routes") {
    const auto layers = read_with_gdal(dir.file(
        "route.gpx", io::export_route(route, request, city(), io::route_format("gpx", ""), 60)));
    CHECK(layer_named(layers, "waypoints").features == stops);
    CHECK(layer_named(layers, "waypoints").field_type("time") == "DateTime");
    CHECK(layer_named(layers, "routes").features == stops - 1);
  }
  SECTION("zipped Shapefile: times as ISO 8601 text, names within 10 characters") {
    const std::string bytes =
        io::export_route(route, request, city(), io::route_format("shp", ""), 60);
    CHECK(bytes.substr(0, 2) == "PK");  // a zip archive
    const auto layers = read_with_gdal("/vsizip/" + dir.file("route.shp.zip", bytes));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "stops").features == stops);
    CHECK(layer_named(layers, "stops").field_type("energy_out") == "Real");
    CHECK(layer_named(layers, "legs").field_type("start_time") == "String");
  }
}

TEST_CASE("the QGroundControl plan takes off, lands at every stop and waits there") {
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute route = geo::plan_route(city(), request);
  REQUIRE(route.plan.status == Status::ok);
  const auto plan = nlohmann::json::parse(
      io::export_route(route, request, city(), io::route_format("plan", ""), 45));
  CHECK(plan["fileType"] == "Plan");
  CHECK(plan["version"] == 1);
  CHECK(plan["groundStation"] == "QGroundControl");
  const auto& mission = plan["mission"];
  CHECK(mission["version"] == 2);
  const auto& source = route.problem.positions[route.plan.stops.front().place];
  CHECK(mission["plannedHomePosition"][0].get<double>() == Approx(source.lat));  // [lat, lon, alt]
  CHECK(mission["plannedHomePosition"][1].get<double>() == Approx(source.lon));
  const auto& items = mission["items"];
  std::vector<int> commands;
  for (std::size_t i = 0; i < items.size(); ++i) {
    CHECK(items[i]["type"] == "SimpleItem");
    CHECK(items[i]["doJumpId"] == i + 1);
    CHECK(items[i]["params"].size() == 7);
    commands.push_back(items[i]["command"].get<int>());
  }
  // takeoff and speed, then per charging stop: waypoint, land, delay, takeoff, speed; then
  // waypoint and land.
  const std::size_t charging_stops = route.plan.stops.size() - 2;
  std::vector<int> expected{22, 178};
  for (std::size_t i = 0; i < charging_stops; ++i)
    expected.insert(expected.end(), {16, 21, 93, 22, 178});
  expected.insert(expected.end(), {16, 21});
  CHECK(commands == expected);
  CHECK(items[0]["params"][6] == 45);  // the cruise altitude
  const auto& target = route.problem.positions[route.plan.stops.back().place];
  CHECK(items.back()["params"][4].get<double>() == Approx(target.lat));
  CHECK(items.back()["params"][5].get<double>() == Approx(target.lon));
  // The schedule's speed: 1.5 km in 25 minutes is 1 m/s.
  CHECK(items[1]["params"][1].get<double>() == Approx(1.0));
  const Stop& first_stop = route.plan.stops[1];
  CHECK(items[4]["params"][0].get<double>() ==
        Approx(std::round((first_stop.depart_min - first_stop.arrive_min) * 60)));
}

TEST_CASE("map layers export and import again unchanged") {
  const TempDir dir;
  const auto gpkg =
      dir.file("city.gpkg", geo::write_layers(geo::map_layers(city()), geo::ExportFormat::gpkg));
  const auto layers = read_with_gdal(gpkg);
  CHECK(layer_named(layers, "landing_places").features == 465);
  CHECK(layer_named(layers, "stores").features == 15);
  CHECK(layer_named(layers, "regions").geometry == "Multi Polygon");
  CHECK(layer_named(layers, "landing_places").field_type("closed_from") == "DateTime");
  const auto again = geo::import_map({gpkg}, {}).map;
  CHECK(again.places.size() == 465);
  CHECK(again.time_zone == "America/Phoenix");
  CHECK(layer_named(read_with_gdal(dir.file("c.kml", geo::write_layers(geo::map_layers(city()),
                                                                       geo::ExportFormat::kml))),
                    "stores")
            .features == 15);
}

TEST_CASE("a place closed while the UAV would be there is left out, and the route re-planned") {
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute open = geo::plan_route(city(), request);
  REQUIRE(open.plan.stops.size() >= 3);
  const Stop& first = open.plan.stops[1];
  const std::string used = open.problem.ids[first.place];
  geo::GeoMap closed = city();
  for (auto& place : closed.places)
    if (place.id == used)
      place.closed = {
          {open.clock.to_utc(first.arrive_min) - 60, open.clock.to_utc(first.depart_min) + 60}};
  const geo::PlannedRoute rerouted = geo::plan_route(closed, request);
  REQUIRE(rerouted.plan.status == Status::ok);
  CHECK(rerouted.left_out == std::vector<std::string>{used});
  for (const Stop& stop : rerouted.plan.stops)
    CHECK(rerouted.problem.ids[stop.place] != used);
  CHECK(rerouted.plan.total_min >= open.plan.total_min - 1e-9);  // the optimum had it
  // Closed on another day: nothing changes.
  for (auto& place : closed.places)
    if (place.id == used)
      place.closed = {{open.clock.to_utc(first.arrive_min) + 86400 * 3,
                       open.clock.to_utc(first.arrive_min) + 86400 * 4}};
  CHECK(geo::plan_route(closed, request).left_out.empty());
}

}  // namespace sunroute::test

namespace sunroute::test {

TEST_CASE("GeoJSON is written by RFC 7946: winding, precision, valid UTF-8, exact numbers") {
  // A clockwise square with a counterclockwise hole: RFC 7946 wants the opposite.
  const geo::Ring outer{{0, 0}, {0, 1}, {1, 1}, {1, 0}, {0, 0}};
  const geo::Ring hole{{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}, {0.25, 0.75}, {0.25, 0.25}};
  geo::FeatureLayer layer{"shapes",
                          geo::GeometryKind::mixed,
                          {{"label", geo::FieldType::string}, {"value", geo::FieldType::real}},
                          {},
                          "",
                          ""};
  layer.features.push_back({geo::GeometryKind::polygon,
                            {{}, {}, {geo::Polygon{{outer, hole}}}},
                            {std::string("bad \xff byte"), 0.1 + 0.2}});
  layer.features.push_back({geo::GeometryKind::point,
                            {{-112.123456789, -0.00000001}, {}, {}},
                            {std::string("quote \" and \\ and \n"), std::monostate{}}});
  const std::string text = geo::write_geojson(layer, R"("extra":{"n":1})");
  const auto collection = nlohmann::json::parse(text);  // throws if not valid JSON (UTF-8 too)
  CHECK(collection["extra"]["n"] == 1);
  CHECK(!collection.contains("crs"));
  auto area = [](const nlohmann::json& ring) {
    double twice = 0;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i)
      twice += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
               ring[i + 1][0].get<double>() * ring[i][1].get<double>();
    return twice;
  };
  CHECK(collection["features"][0]["geometry"]["type"] == "Polygon");  // one polygon
  const auto& rings = collection["features"][0]["geometry"]["coordinates"];
  CHECK(area(rings[0]) > 0);  // exterior counterclockwise
  CHECK(area(rings[1]) < 0);  // hole clockwise
  const auto& properties = collection["features"][0]["properties"];
  CHECK(properties["label"] == "bad \xEF\xBF\xBD byte");
  CHECK(properties["value"].get<double>() == 0.1 + 0.2);  // the same double, not 0.3
  const auto& point = collection["features"][1];
  CHECK(point["geometry"]["coordinates"].dump() == "[-112.1234568,0]");
  CHECK(point["properties"]["label"] == "quote \" and \\ and \n");
  CHECK(point["properties"]["value"].is_null());
  const TempDir dir;
  const auto layers = read_with_gdal(dir.file("shapes.geojson", text));
  REQUIRE(layers.size() == 1);
  CHECK(layers[0].features == 2);
}

TEST_CASE("GeoJSON coordinates are printf's %.7f without trailing zeros, for any position") {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> lon(-180, 180), lat(-90, 90);
  geo::FeatureLayer layer;
  layer.name = "points";
  std::vector<geo::LonLat> positions{{0, -0.0}, {-0.00000004, 0.00000005}, {179.99999996, -90}};
  for (int i = 0; i < 500; ++i)
    positions.push_back({lon(random), lat(random)});
  for (const geo::LonLat& p : positions) {
    geo::Feature feature;
    feature.geometry.point = p;
    layer.features.push_back(feature);
  }
  // The independent formatting: C's printf, then the zeros and a bare "-0" trimmed.
  auto expected = [](double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.7f", value);
    std::string out(text);
    while (out.back() == '0')
      out.pop_back();
    if (out.back() == '.') out.pop_back();
    return out == "-0" ? std::string("0") : out;
  };
  const auto collection = nlohmann::json::parse(geo::write_geojson(layer));
  REQUIRE(collection["features"].size() == positions.size());
  const std::string text = geo::write_geojson(layer);
  std::size_t at = 0;
  for (const geo::LonLat& p : positions) {
    const std::string written = "[" + expected(p.lon) + "," + expected(p.lat) + "]";
    at = text.find("\"coordinates\":", at);
    REQUIRE(at != std::string::npos);
    at += 14;
    INFO(p.lon << ", " << p.lat);
    CHECK(text.compare(at, written.size(), written) == 0);
  }
}

}  // namespace sunroute::test
