// Routes on a real map (geo/route.hpp) with their clock and closures, map layers exported and
// read again with GDAL (geo/layers.hpp, geo/export.hpp), and the GeoJSON writer. (A route's
// export in every format is server/io's: tests/io/test_route_export.cpp.)
#include <catch2/catch.hpp>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/charging.hpp"
#include "core/validator.hpp"
#include "geo/import.hpp"
#include "geo/layers.hpp"
#include "geo/route.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {

TEST_CASE("a route on the sample city replays and converts its clock to real times") {
  for (const char* model : {"static", "kaplanis", "solar-position"}) {
    INFO(model);
    const geo::RouteRequest request = downtown_to("P0250", model);
    const geo::PlannedRoute route = geo::plan_route(sample_city_map(), request);
    REQUIRE(route.plan.status == Status::ok);
    const auto charging = make_charging_model(route.problem.instance);
    CHECK(validate_plan(route.problem.instance, *charging, route.plan).empty());
    // Leaving at 08:00 MST is minute 120 of the core's clock, 15:00 UTC.
    CHECK(route.plan.stops.front().depart_min == Approx(120));
    CHECK(geo::format_iso8601_utc(route.clock.to_utc(route.plan.stops.front().depart_min)) ==
          "2026-06-21T15:00:00Z");
  }
}

TEST_CASE("map layers export and import again unchanged") {
  const TempDir dir;
  const auto gpkg = dir.file(
      "city.gpkg", geo::write_layers(geo::map_layers(sample_city_map()), geo::ExportFormat::gpkg));
  const auto layers = read_with_gdal(gpkg);
  CHECK(layer_named(layers, "landing_places").features == 465);
  CHECK(layer_named(layers, "stores").features == 15);
  CHECK(layer_named(layers, "regions").geometry == "Multi Polygon");
  CHECK(layer_named(layers, "landing_places").field_type("closed_from") == "DateTime");
  const auto again = geo::import_map({gpkg}, {}).map;
  CHECK(again.places.size() == 465);
  CHECK(again.time_zone == "America/Phoenix");
  CHECK(layer_named(
            read_with_gdal(dir.file("c.kml", geo::write_layers(geo::map_layers(sample_city_map()),
                                                               geo::ExportFormat::kml))),
            "stores")
            .features == 15);
}

TEST_CASE(
    "a place closed while the UAV would be there is avoided while closed, and the route "
    "re-planned") {
  const geo::RouteRequest request = downtown_to("P0250");
  const geo::PlannedRoute open = geo::plan_route(sample_city_map(), request);
  REQUIRE(open.plan.stops.size() >= 3);
  const Stop& first = open.plan.stops[1];
  const std::string used = open.problem.ids[first.place];
  geo::GeoMap closed = sample_city_map();
  for (auto& place : closed.places)
    if (place.id == used)
      place.closed = {
          {open.clock.to_utc(first.arrive_min) - 60, open.clock.to_utc(first.depart_min) + 60}};
  const geo::PlannedRoute rerouted = geo::plan_route(closed, request);
  REQUIRE(rerouted.plan.status == Status::ok);
  CHECK(rerouted.left_out.empty());  // the exact solver honoured the closure itself
  const geo::LandingPlace* closed_place = nullptr;
  for (const auto& place : closed.places)
    if (place.id == used) closed_place = &place;
  REQUIRE(closed_place);
  for (const Stop& stop : rerouted.plan.stops)
    if (rerouted.problem.ids[stop.place] == used)
      CHECK_FALSE(geo::closed_during(*closed_place, rerouted.clock.to_utc(stop.arrive_min),
                                     rerouted.clock.to_utc(stop.depart_min)));
  CHECK(rerouted.plan.total_min >= open.plan.total_min - 1e-9);  // the optimum had it
  // Never worse than the route that never lands there at all (the place removed from the map).
  geo::GeoMap without = sample_city_map();
  std::erase_if(without.places, [&](const geo::LandingPlace& place) { return place.id == used; });
  const geo::PlannedRoute avoiding = geo::plan_route(without, request);
  REQUIRE(avoiding.plan.status == Status::ok);
  CHECK(rerouted.plan.total_min <= avoiding.plan.total_min + 1e-6);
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

TEST_CASE("GeoJSON writes every real number as a real, so GIS clients type the field Real") {
  // Issue 17: a stop's wait_min of 0 or 720 was written 0 and 720, so GDAL and QGIS typed the
  // field Integer from the first features and truncated 585.9999999999995 to 585 later on.
  geo::FeatureLayer layer{
      "stops", geo::GeometryKind::point, {{"wait_min", geo::FieldType::real}}, {}, "", ""};
  for (const double value : {0.0, 720.0, -3.0, 1e20, 585.9999999999995, 2.5e-12})
    layer.features.push_back({geo::GeometryKind::point, {{1, 2}, {}, {}}, {value}});
  const std::string text = geo::write_geojson(layer);
  for (const char* written :
       {"\"wait_min\":0.0}", "\"wait_min\":720.0}", "\"wait_min\":-3.0}", "\"wait_min\":1e+20}",
        "\"wait_min\":585.9999999999995}", "\"wait_min\":2.5e-12}"})
    CHECK_THAT(text, Catch::Contains(written));
  const TempDir dir;
  const auto layers = read_with_gdal(dir.file("stops.geojson", text));
  REQUIRE(layers.size() == 1);
  CHECK(layers[0].field_type("wait_min") == "Real");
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
