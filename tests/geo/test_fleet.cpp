// Fleet dispatch on real maps (geo/fleet.hpp, geo/missions.hpp): the GeoMap -> FleetMap
// conversion, points, missions and weather areas into the core's terms, the day back as
// temporal GeoJSON read by GDAL, and the mission generator.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <set>

#include "core/dispatch/simulation.hpp"
#include "geo/clock.hpp"
#include "geo/export.hpp"
#include "geo/fleet.hpp"
#include "geo/frame.hpp"
#include "geo/geo_error.hpp"
#include "geo/import.hpp"
#include "geo/missions.hpp"
#include "geo/regions.hpp"
#include "geo/route.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

// Two stores 3 km apart and landing places between them; P3 closed for an hour on the day.
geo::GeoMap small_city() {
  geo::GeoMap map;
  map.name = "small";
  map.time_zone = "America/Phoenix";
  map.stores = {{"S1", "west", kPhoenix, 2, 1.0}, {"S2", "east", km_from(kPhoenix, 3, 0), 3, 0.9}};
  auto place = [&](const std::string& id, double east, double north, const std::string& store,
                   int capacity) {
    geo::LandingPlace p;
    p.id = id;
    p.name = "Rooftop " + id;
    p.position = km_from(kPhoenix, east, north);
    p.rho = 0.8;
    p.capacity = capacity;
    p.store_id = store;
    return p;
  };
  map.places = {place("P1", 1, 0, "S1", 2), place("P2", 1.5, 0.5, "S1", 1),
                place("P3", 2, 0, "S2", 3), place("P4", 2.5, -0.5, "", 1)};
  const double day = geo::parse_iso8601("2025-03-20T10:00:00", map.time_zone);
  map.places[2].closed = {{day, day + 3600}};
  return map;
}

const geo::UtcSeconds kDay = 1742482800;  // 2025-03-20T15:00:00Z, 08:00 in Phoenix

}  // namespace

TEST_CASE("a GeoMap becomes a FleetMap: stores first, km, capacity, closures on the day's clock") {
  const geo::RoutingMap routing = geo::prepare_routing_map(small_city());
  const geo::FleetGeoMap map = geo::fleet_map(routing, kDay);
  REQUIRE(map.fleet.places.size() == 6);
  REQUIRE(map.fleet.stores.size() == 2);
  CHECK(map.fleet.places[0].id == "S1");
  CHECK(map.fleet.places[2].id == "P1");
  // Distances in km agree with the geodesic (the frame's scale divided out).
  const auto& s1 = map.fleet.places[0];
  const auto& s2 = map.fleet.places[1];
  CHECK(std::hypot(s2.x_km - s1.x_km, s2.y_km - s1.y_km) == Approx(3.0).epsilon(1e-4));
  // A store holds its fleet; its UAVs come from fleet_size unless overridden.
  CHECK(map.fleet.stores[0].uavs == 2);
  CHECK(map.fleet.stores[1].uavs == 3);
  CHECK(map.fleet.places[1].capacity == 3);
  CHECK(map.fleet.places[3].capacity == 1);  // P2
  CHECK(geo::fleet_map(routing, kDay, {5}).fleet.stores[0].uavs == 5);
  // Regions from the partition; P4 has none and goes to the nearest store, with a warning.
  CHECK(map.fleet.region == std::vector<dispatch::StoreIndex>{0, 1, 0, 0, 1, 1});
  REQUIRE(map.warnings.size() == 1);
  CHECK_THAT(map.warnings[0], Catch::Contains("P4"));
  // The clock: minute 0 is 06:00 local (13:00 UTC in Phoenix); P3's 10:00-11:00 is 240-300.
  CHECK(map.clock.origin == Approx(kDay - 2 * 3600));
  REQUIRE(map.fleet.places[4].closed.size() == 1);
  CHECK(map.fleet.places[4].closed[0].from_min == Approx(240));
  CHECK(map.fleet.places[4].closed[0].to_min == Approx(300));
  CHECK(map.to_utc(map.to_core(kDay)) == Approx(kDay));
  CHECK(dispatch::fleet_problems(map.fleet, {}).empty());
}

TEST_CASE("missions: places by id, points become places, errors name where they are") {
  const geo::RoutingMap routing = geo::prepare_routing_map(small_city());
  geo::FleetGeoMap map = geo::fleet_map(routing, kDay);
  geo::MissionSpec spec;
  spec.id = "M1";
  spec.to = "P2";
  spec.release = kDay + 600;
  spec.weight = 2;
  spec.store = "S2";
  spec.where = "missions.csv, line 2";
  const dispatch::Mission mission = geo::to_mission(map, spec);
  CHECK(mission.destination == 3);
  CHECK(mission.release_min == Approx(130));
  CHECK(mission.weight == 2);
  CHECK(mission.store == dispatch::StoreIndex{1});

  SECTION("a point is a place of capacity 1 with its nearest place's rho, once") {
    geo::MissionSpec point = spec;
    point.to.clear();
    point.point = km_from(kPhoenix, 1.1, 0.1);
    const auto first = geo::to_mission(map, point).destination;
    CHECK(first == 6);
    CHECK(map.fleet.places[first].capacity == 1);
    CHECK(map.fleet.places[first].rho == 0.8);
    CHECK(map.is_point[first]);
    CHECK(map.fleet.region[first] == 0);
    CHECK(map.fleet.places[first].id.rfind("@-112.", 0) == 0);
    CHECK(geo::to_mission(map, point).destination == first);  // the same place again
    CHECK(map.fleet.places.size() == 7);
  }
  SECTION("an unknown place, a store, an unknown store and an early release are errors") {
    auto message = [&](geo::MissionSpec bad) {
      try {
        geo::to_mission(map, bad);
      } catch (const geo::GeoError& error) {
        return std::string(error.what());
      }
      return std::string("no error");
    };
    geo::MissionSpec bad = spec;
    bad.to = "P9";
    CHECK(message(bad) == "missions.csv, line 2, field to: no landing place \"P9\"");
    bad.to = "S1";
    CHECK_THAT(message(bad), Catch::Contains("is a store"));
    bad = spec;
    bad.store = "S7";
    CHECK(message(bad) == "missions.csv, line 2, field store: no store \"S7\"");
    bad = spec;
    bad.release = kDay - 3 * 3600;  // 05:00: before 06:00 of day 0
    CHECK_THAT(message(bad), Catch::StartsWith("missions.csv, line 2, field release: the release"));
  }
}

TEST_CASE("weather areas become rings in km, and a bow tie is refused with GEOS's reason") {
  const geo::RoutingMap routing = geo::prepare_routing_map(small_city());
  const geo::FleetGeoMap map = geo::fleet_map(routing, kDay);
  geo::WeatherArea area;
  area.id = "storm";
  area.kind = dispatch::WeatherKind::cloud;
  area.factor = 0.25;
  area.from = kDay;
  area.to = kDay + 7200;
  area.where = "weather.geojson, feature 0";
  const geo::Ring square{km_from(kPhoenix, 0.5, -0.5), km_from(kPhoenix, 1.5, -0.5),
                         km_from(kPhoenix, 1.5, 0.5), km_from(kPhoenix, 0.5, 0.5),
                         km_from(kPhoenix, 0.5, -0.5)};
  area.polygons = {geo::Polygon{{square}}};
  const auto reports = geo::to_weather_reports(map, area);
  REQUIRE(reports.size() == 1);
  const dispatch::WeatherReport& report = reports[0];
  CHECK(report.id == "storm");
  CHECK(report.factor == 0.25);
  CHECK(report.window.from_min == Approx(120));
  CHECK(report.window.to_min == Approx(240));
  CHECK(report.arrival_min == Approx(120));  // no arrival: at the window's start
  REQUIRE(report.ring.size() == 4);
  // P1 (1 km east) is inside, relative to S1 at the frame's own position.
  const auto& p1 = map.fleet.places[2];
  const auto& s1 = map.fleet.places[0];
  double min_x = 1e9, max_x = -1e9;
  for (const auto& [x, y] : report.ring)
    min_x = std::min(min_x, x - s1.x_km), max_x = std::max(max_x, x - s1.x_km);
  CHECK(min_x == Approx(0.5).margin(0.01));  // UTM grid north is not true north
  CHECK(max_x == Approx(1.5).margin(0.01));
  CHECK(p1.x_km - s1.x_km == Approx(1.0).margin(1e-3));

  SECTION("a MultiPolygon is one report per polygon") {
    area.polygons.push_back(area.polygons[0]);
    const auto two = geo::to_weather_reports(map, area);
    REQUIRE(two.size() == 2);
    CHECK(two[1].id == "storm#2");
  }
  SECTION("a self-intersecting ring") {
    const geo::Ring bow{km_from(kPhoenix, 0, 0), km_from(kPhoenix, 1, 1), km_from(kPhoenix, 1, 0),
                        km_from(kPhoenix, 0, 1), km_from(kPhoenix, 0, 0)};
    area.polygons = {geo::Polygon{{bow}}};
    try {
      geo::to_weather_reports(map, area);
      FAIL("no error");
    } catch (const geo::GeoError& error) {
      CHECK(error.where().field == "geometry");
      CHECK_THAT(error.what(), Catch::Contains("Self-intersection at ["));
      // Where the ring crosses itself, in the report's own lon/lat: 0.5 km east and north.
      const std::string text = error.what();
      double lon = 0, lat = 0;
      REQUIRE(std::sscanf(text.c_str() + text.find(" at [") + 5, "%lf, %lf", &lon, &lat) == 2);
      const geo::LonLat crossing = km_from(kPhoenix, 0.5, 0.5);
      CHECK(lon == Approx(crossing.lon).margin(1e-5));
      CHECK(lat == Approx(crossing.lat).margin(1e-5));
    }
  }
  SECTION("a ring that is not closed, and one far from the map") {
    geo::Ring open = square;
    open.back() = km_from(kPhoenix, 0.6, -0.5);
    area.polygons = {geo::Polygon{{open}}};
    CHECK_THROWS_WITH(geo::to_weather_reports(map, area), Catch::Contains("end where it starts"));
    geo::Ring swapped;
    for (const geo::LonLat& p : square)
      swapped.push_back({p.lat, p.lon});  // [lat, lon] by mistake
    area.polygons = {geo::Polygon{{swapped}}};
    CHECK_THROWS_WITH(geo::to_weather_reports(map, area), Catch::Contains("[lon, lat]"));
  }
}

TEST_CASE("a simulated day as GeoJSON: GDAL reads start_time and end_time as DateTime") {
  const geo::RoutingMap routing = geo::prepare_routing_map(small_city());
  geo::FleetGeoMap map = geo::fleet_map(routing, kDay);
  dispatch::SimulationInput input;
  for (const char* to : {"P1", "P2", "P3"}) {
    geo::MissionSpec spec;
    spec.id = std::string("M-") + to;
    spec.to = to;
    spec.release = kDay;
    input.missions.push_back(geo::to_mission(map, spec));
  }
  input.map = map.fleet;
  input.settings.charging_model = "static";
  input.settings.emergency_algorithm = "exact";
  const dispatch::SimulationResult result = dispatch::simulate(input);
  REQUIRE(result.capacity_violations.empty());
  const geo::FeatureLayer layer = geo::fleet_day_layer(map, result, 2000);
  std::set<std::string> kinds;
  for (const geo::Feature& feature : layer.features)
    kinds.insert(std::get<std::string>(feature.values[0]));
  CHECK(kinds == std::set<std::string>{"flight", "ground", "reservation", "delivery"});
  const TempDir dir;
  const std::string file = dir.file("day.geojson", geo::write_geojson(layer));
  const auto layers = read_with_gdal(file);
  REQUIRE(layers.size() == 1);
  CHECK(layers[0].field_type("start_time") == "DateTime");
  CHECK(layers[0].field_type("end_time") == "DateTime");
  CHECK(layers[0].features == static_cast<long long>(layer.features.size()));
}

TEST_CASE("the mission generator: a seed gives the same day, peaks morning and evening") {
  const geo::GeoMap city = [] {
    geo::ImportResult imported = geo::import_map({sample_city("phoenix.gpkg")}, {});
    geo::partition(imported.map, geo::LocalFrame::for_map(imported.map));
    return imported.map;
  }();
  geo::MissionGenerator spec;
  spec.count = 400;
  spec.seed = 7;
  spec.point_share = 0.1;
  const auto day = geo::generate_missions(city, spec);
  REQUIRE(day.size() == 400);
  const auto again = geo::generate_missions(city, spec);
  for (std::size_t i = 0; i < day.size(); ++i) {
    CHECK(day[i].to == again[i].to);
    CHECK(day[i].release == again[i].release);
  }
  spec.seed = 8;
  CHECK(geo::generate_missions(city, spec)[0].release != day[0].release);
  // Opening hours, in order, and more releases in the peak hours than in the quiet ones.
  const double open = geo::parse_iso8601("2025-03-20T07:00:00", city.time_zone);
  int morning = 0, midday = 0, evening = 0, points = 0;
  for (std::size_t i = 0; i < day.size(); ++i) {
    const double hours = (day[i].release - open) / 3600 + 7;
    CHECK(hours >= 7);
    CHECK(hours < 19);
    if (i > 0) CHECK(day[i].release >= day[i - 1].release);
    if (hours >= 9 && hours < 11) ++morning;
    if (hours >= 12.5 && hours < 14.5) ++midday;
    if (hours >= 16 && hours < 18) ++evening;
    if (day[i].point) ++points;
  }
  CHECK(morning > 2 * midday);
  CHECK(evening > 2 * midday);
  CHECK(points > 20);
  CHECK(points < 70);
  CHECK(day[0].id == "M00001");
  spec.date = "2025-13-01";
  CHECK_THROWS_AS(geo::generate_missions(city, spec), geo::GeoError);
}

}  // namespace sunroute::test
