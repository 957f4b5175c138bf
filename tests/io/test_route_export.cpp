// A planned route exported in every format (server/io/route_export.hpp) and read again with
// GDAL, and the QGroundControl plan.
#include <catch2/catch.hpp>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include "core/uav_profile.hpp"
#include "geo/route.hpp"
#include "server/io/route_export.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {

TEST_CASE("a route exports to every format and reads back with the right fields and counts") {
  const TempDir dir;
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute route = geo::plan_route(sample_city_map(), request);
  REQUIRE(route.plan.status == Status::ok);
  const long long stops = static_cast<long long>(route.plan.stops.size());
  REQUIRE(stops >= 3);

  SECTION("GeoJSON: RFC 7946, with times as DateTime fields and the totals on the collection") {
    const std::string text =
        io::export_route(route, request, sample_city_map(), io::route_format("geojson", ""), 60);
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
    const auto layers =
        read_with_gdal(dir.file("route.gpkg", io::export_route(route, request, sample_city_map(),
                                                               io::route_format("gpkg", ""), 60)));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "legs").geometry == "Line String");
    CHECK(layer_named(layers, "legs").field_type("start_time") == "DateTime");
    CHECK(layer_named(layers, "stops").features == stops);
    CHECK(layer_named(layers, "stops").field_type("energy_in") == "Real");
  }
  SECTION("KML") {
    const auto layers =
        read_with_gdal(dir.file("route.kml", io::export_route(route, request, sample_city_map(),
                                                              io::route_format("kml", ""), 60)));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "stops").features == stops);
  }
  SECTION("GPX: stops as waypoints with times, legs as routes") {
    const auto layers =
        read_with_gdal(dir.file("route.gpx", io::export_route(route, request, sample_city_map(),
                                                              io::route_format("gpx", ""), 60)));
    CHECK(layer_named(layers, "waypoints").features == stops);
    CHECK(layer_named(layers, "waypoints").field_type("time") == "DateTime");
    CHECK(layer_named(layers, "routes").features == stops - 1);
  }
  SECTION("zipped Shapefile: times as ISO 8601 text, names within 10 characters") {
    const std::string bytes =
        io::export_route(route, request, sample_city_map(), io::route_format("shp", ""), 60);
    CHECK(bytes.substr(0, 2) == "PK");  // a zip archive
    const auto layers = read_with_gdal("/vsizip/" + dir.file("route.shp.zip", bytes));
    CHECK(layer_named(layers, "legs").features == stops - 1);
    CHECK(layer_named(layers, "stops").features == stops);
    CHECK(layer_named(layers, "stops").field_type("energy_out") == "Real");
    CHECK(layer_named(layers, "legs").field_type("start_time") == "String");
  }
}

TEST_CASE("the GIS files say which drone and payload the route was planned for") {
  const TempDir dir;
  geo::RouteRequest request = downtown_to("P0250");
  UavProfile x6;
  x6.id = "x6";
  x6.name = "six km";
  x6.max_range_km = 6;
  x6.max_flight_min = 6.0 / 54 * 60;  // 54 km/h
  x6.max_payload_kg = 2.5;
  x6.range_at_max_payload_km = 4;
  request.uav = x6.uav(2.0);
  request.uav_profile = x6.id;
  request.uav_name = x6.name;
  request.payload_kg = 2.0;
  const geo::PlannedRoute route = geo::plan_route(sample_city_map(), request);
  REQUIRE(route.plan.status == Status::ok);
  auto file = [&](const char* format) {
    return io::export_route(route, request, sample_city_map(), io::route_format(format, ""), 60);
  };
  const std::string expected =
      "Drone x6 (six km), payload 2 kg: range 4.4 km in 4.889 min, reserve 0.";
  // GeoPackage: the request's members as dataset metadata, the description on each layer.
  const std::string gpkg = dir.file("route.gpkg", file("gpkg"));
  GDALDatasetUniquePtr dataset(GDALDataset::Open(gpkg.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY,
                                                 nullptr, nullptr, nullptr));
  REQUIRE(dataset);
  CHECK(std::string(dataset->GetMetadataItem("sunroute_uav")) == "x6");
  CHECK(std::string(dataset->GetMetadataItem("sunroute_payload_kg")) == "2.0");
  CHECK(std::string(dataset->GetMetadataItem("sunroute_max_range_km")) == "4.4");
  CHECK_THAT(std::string(dataset->GetLayerByName("legs")->GetMetadataItem("DESCRIPTION")),
             Catch::Contains(expected));
  // KML: the document's name and description; GPX: every route's and waypoint's <desc>.
  const std::string kml = file("kml");
  CHECK_THAT(kml, Catch::Contains("<name>sunroute route S01 to P0250</name>"));
  CHECK_THAT(kml, Catch::Contains(expected));
  const std::string gpx = file("gpx");
  std::size_t descriptions = 0;
  for (std::size_t at = gpx.find("<desc>"); at != std::string::npos;
       at = gpx.find("<desc>", at + 1))
    ++descriptions;
  CHECK(descriptions == 2 * route.plan.stops.size() - 1);  // each stop and each leg
  CHECK_THAT(gpx, Catch::Contains(expected));
}

TEST_CASE("the QGroundControl plan takes off, lands at every stop and waits there") {
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute route = geo::plan_route(sample_city_map(), request);
  REQUIRE(route.plan.status == Status::ok);
  const auto plan = nlohmann::json::parse(
      io::export_route(route, request, sample_city_map(), io::route_format("plan", ""), 45));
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

}  // namespace sunroute::test
