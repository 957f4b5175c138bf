// The OGC API's route layers (map-N-route-legs, map-N-route-stops), paged, filtered and counted
// in SQL, against an independent answer: every stored route's GeoJSON (GET /api/v1/routes/{id})
// filtered here by hand, as the server did before issue 14. And the backfill of routes stored
// before the route_features table existed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <set>
#include <string>
#include <vector>

#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "tests/api/api_fixture.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

// Routes from three stores to places all over the city, at three times of day.
std::vector<std::int64_t> plan_routes(const ApiFixture& f) {
  std::vector<std::int64_t> ids;
  const std::vector<std::pair<std::string, std::string>> trips{
      {"S01", "P0250"}, {"S02", "P0100"}, {"S03", "P0020"}, {"S01", "P0300"}, {"S04", "P0042"}};
  int hour = 7;
  for (const auto& [from, to] : trips) {
    const std::string body = R"({"from":")" + from + R"(","to":")" + to +
                             R"(","depart":"2026-06-21T)" + std::to_string(hour) +
                             R"(:00:00","charging":"static"})";
    hour += 2;
    const api::Response answer = f.call(http::verb::post, "/api/v1/maps/1/routes", body);
    REQUIRE(answer.result_int() == 201);
    const std::string location(answer[http::field::location]);  // /api/v1/routes/{id}
    ids.push_back(std::stoll(location.substr(location.rfind('/') + 1)));
  }
  return ids;
}

struct Query {
  std::string kind;  // leg, stop
  std::optional<std::array<double, 4>> bbox;
  std::optional<std::pair<double, double>> span;
};

void extend(const json& coordinates, std::array<double, 4>& box) {
  if (coordinates.is_array() && coordinates.size() >= 2 && coordinates[0].is_number()) {
    box[0] = std::min(box[0], coordinates[0].get<double>());
    box[1] = std::min(box[1], coordinates[1].get<double>());
    box[2] = std::max(box[2], coordinates[0].get<double>());
    box[3] = std::max(box[3], coordinates[1].get<double>());
    return;
  }
  if (coordinates.is_array())
    for (const json& part : coordinates)
      extend(part, box);
}

// Every feature the query keeps, in order, from the routes' own GeoJSON.
std::vector<json> by_hand(const ApiFixture& f, const std::vector<std::int64_t>& routes,
                          const Query& query) {
  std::vector<json> kept;
  for (const std::int64_t id : routes) {
    const json route = body_of(f.call(http::verb::get, "/api/v1/routes/" + std::to_string(id)));
    for (json feature : route.at("features")) {
      json& properties = feature["properties"];
      if (properties.value("kind", "") != query.kind) continue;
      if (query.bbox) {
        std::array<double, 4> box{180, 90, -180, -90};
        extend(feature["geometry"]["coordinates"], box);
        const auto& b = *query.bbox;
        if (!(box[0] <= b[2] && box[2] >= b[0] && box[1] <= b[3] && box[3] >= b[1])) continue;
      }
      if (query.span && properties["start_time"].is_string() &&
          properties["end_time"].is_string()) {
        const double start = geo::parse_iso8601(properties["start_time"].get<std::string>(), "UTC");
        const double end = geo::parse_iso8601(properties["end_time"].get<std::string>(), "UTC");
        if (end < query.span->first || start > query.span->second) continue;
      }
      properties["route_id"] = id;
      feature["id"] = std::to_string(id) + "-" + std::to_string(properties.value("seq", 0));
      kept.push_back(std::move(feature));
    }
  }
  return kept;
}

std::string items_url(const Query& query, std::size_t limit, std::size_t offset,
                      const std::string& datetime) {
  std::string url = "/ogcapi/collections/map-1-route-" +
                    std::string(query.kind == "leg" ? "legs" : "stops") +
                    "/items?limit=" + std::to_string(limit) + "&offset=" + std::to_string(offset);
  if (query.bbox) {
    const auto& b = *query.bbox;
    url += "&bbox=" + std::to_string(b[0]) + "," + std::to_string(b[1]) + "," +
           std::to_string(b[2]) + "," + std::to_string(b[3]);
  }
  if (!datetime.empty()) url += "&datetime=" + datetime;
  return url;
}

}  // namespace

TEST_CASE("route layers page, filter and count as the routes' own GeoJSON says") {
  const ApiFixture f;
  const std::vector<std::int64_t> routes = plan_routes(f);
  // bbox: the centre of the city (std::to_string writes six decimals, parsed back exactly)
  const std::array<double, 4> centre{-112.1, 33.42, -112.0, 33.5};
  const std::string evening = "2026-06-21T18:00:00Z/2026-06-22T03:00:00Z";
  const std::pair<double, double> evening_span{geo::parse_iso8601("2026-06-21T18:00:00Z", "UTC"),
                                               geo::parse_iso8601("2026-06-22T03:00:00Z", "UTC")};
  for (const std::string kind : {"leg", "stop"}) {
    for (int filter = 0; filter < 4; ++filter) {
      Query query{kind, std::nullopt, std::nullopt};
      std::string datetime;
      if (filter & 1) query.bbox = centre;
      if (filter & 2) query.span = evening_span, datetime = evening;
      const std::vector<json> expected = by_hand(f, routes, query);
      if (filter == 0) REQUIRE(expected.size() >= 10);  // enough to page through
      for (const auto& [limit, offset] : {std::pair<std::size_t, std::size_t>{100, 0},
                                          {3, 0},
                                          {3, 3},
                                          {4, 5},
                                          {2, expected.size()},
                                          {5, expected.size() + 7}}) {
        INFO(kind << " filter " << filter << " limit " << limit << " offset " << offset);
        const json page =
            body_of(f.call(http::verb::get, items_url(query, limit, offset, datetime)));
        CHECK(page["numberMatched"] == expected.size());
        std::vector<json> want;
        for (std::size_t i = offset; i < expected.size() && want.size() < limit; ++i)
          want.push_back(expected[i]);
        CHECK(page["numberReturned"] == want.size());
        CHECK(page["features"] == json(want));
        bool has_next = false;
        for (const json& link : page["links"])
          has_next = has_next || link["rel"] == "next";
        CHECK(has_next == (offset + want.size() < expected.size()));
      }
    }
  }
  // One feature by its id, from either layer; ids must be written exactly as served.
  const json leg = by_hand(f, routes, {"leg", std::nullopt, std::nullopt}).at(4);
  const json one = body_of(f.call(http::verb::get, "/ogcapi/collections/map-1-route-legs/items/" +
                                                       leg["id"].get<std::string>()));
  CHECK(one["properties"] == leg["properties"]);
  CHECK(one["geometry"] == leg["geometry"]);
  const std::string id = leg["id"].get<std::string>();
  for (const std::string& wrong :
       {"0" + id, id + "x", id.substr(0, id.find('-')), std::string("-1-1")})
    CHECK(f.call(http::verb::get, "/ogcapi/collections/map-1-route-legs/items/" + wrong)
              .result_int() == 404);
}

TEST_CASE("routes stored before the route_features table are backfilled by the migration") {
  TempDir dir;
  const std::string path = dir.path("old.db");
  std::string before;
  {
    db::Database database(path);
    insert_sample_city(database);
    api::Api api{database, {}};
    for (const std::string to : {"P0250", "P0100"}) {
      const api::Response answer =
          api(request_to(http::verb::post, "/api/v1/maps/1/routes",
                         R"({"from":"S01","to":")" + to +
                             R"(","depart":"2026-06-21T08:00:00","charging":"static"})"));
      REQUIRE(answer.result_int() == 201);
    }
    before = api(request_to(http::verb::get, "/ogcapi/collections/map-1-route-stops/items")).body();
  }
  {
    // The database as schema version 3 left it: no view, no table (and none of the later ones).
    sqlite3* raw = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &raw) == SQLITE_OK);
    REQUIRE(sqlite3_exec(raw,
                         "DROP VIEW route_feature_rows; DROP TABLE route_features;"
                         " DROP TABLE fleet_checkpoints; DROP TABLE uav_profiles;"
                         " PRAGMA user_version = 3;",
                         nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(raw);
  }
  db::Database database(path);
  api::Api api{database, {}};
  const json page =
      body_of(api(request_to(http::verb::get, "/ogcapi/collections/map-1-route-stops/items")));
  const json original = json::parse(before);
  CHECK(page["numberMatched"] == original["numberMatched"]);
  CHECK(page["numberMatched"].get<int>() > 4);
  CHECK(page["features"] == original["features"]);
}

TEST_CASE("a route's index rows are what migration 4's view derives from its stored GeoJSON") {
  // The server indexes a route's features as it writes them (io::index_features); the view
  // route_feature_rows derives the same rows from the stored text in SQL. Column by column,
  // within rounding (the view's times go through julianday, its boxes through SQLite's atof).
  const ApiFixture f;
  plan_routes(f);
  sqlite3* raw = nullptr;
  REQUIRE(sqlite3_open(f.dir.path("api.db").c_str(), &raw) == SQLITE_OK);
  auto scalar = [raw](const std::string& sql) {
    sqlite3_stmt* statement = nullptr;
    REQUIRE(sqlite3_prepare_v2(raw, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(statement) == SQLITE_ROW);
    const auto value = sqlite3_column_int64(statement, 0);
    sqlite3_finalize(statement);
    return value;
  };
  const auto rows = scalar("SELECT count(*) FROM route_features");
  CHECK(rows > 20);
  CHECK(scalar("SELECT count(*) FROM route_feature_rows") == rows);
  const char* close = "(a.{0} IS b.{0} OR abs(a.{0} - b.{0}) < {1})";
  auto near = [close](const std::string& column, const std::string& tolerance) {
    std::string text = close;
    for (std::size_t at; (at = text.find("{0}")) != std::string::npos;)
      text.replace(at, 3, column);
    text.replace(text.find("{1}"), 3, tolerance);
    return text;
  };
  CHECK(scalar("SELECT count(*) FROM route_features AS a JOIN route_feature_rows AS b"
               " USING (route_id, position)"
               " WHERE a.map_id = b.map_id AND a.kind = b.kind AND a.seq = b.seq AND " +
               near("west", "1e-12") + " AND " + near("south", "1e-12") + " AND " +
               near("east", "1e-12") + " AND " + near("north", "1e-12") + " AND " +
               near("start_utc_s", "1e-3") + " AND " + near("end_utc_s", "1e-3") +
               " AND json(json_set(a.feature_json, '$.id', a.route_id || '-' || a.seq,"
               "  '$.properties.route_id', a.route_id)) = json(b.feature_json)") == rows);
  // Legs and stops with times, and boxes: not a table of NULLs agreeing with NULLs.
  CHECK(scalar("SELECT count(*) FROM route_features WHERE west IS NULL OR start_utc_s IS NULL") ==
        0);
  sqlite3_close(raw);
}

TEST_CASE("bbox: heights, the antimeridian and bad boxes, in memory and in SQL") {
  // OGC API - Features Part 1, 7.15.3: six numbers carry heights (not filtered on); a west
  // greater than the east crosses the antimeridian: the box is [west, 180] and [-180, east], so
  // it keeps exactly the features of the two halves together; south > north and longitudes
  // outside [-180, 180] are errors.
  const ApiFixture f;
  plan_routes(f);
  auto ids = [&f](const std::string& collection, const std::string& bbox) {
    const api::Response answer = f.call(
        http::verb::get, "/ogcapi/collections/" + collection + "/items?limit=10000&bbox=" + bbox);
    INFO(collection << " bbox=" << bbox << ": " << answer.body().substr(0, 200));
    REQUIRE(answer.result_int() == 200);
    std::set<std::string> found;
    const json page = body_of(answer);
    for (const json& feature : page["features"])
      found.insert(feature["id"].dump());
    return found;
  };
  for (const std::string collection : {"map-1-landing-places", "map-1-route-stops"}) {
    INFO(collection);
    const auto flat = ids(collection, "-112.2,33.3,-111.9,33.6");
    CHECK(!flat.empty());
    CHECK(ids(collection, "-112.2,33.3,-100,-111.9,33.6,5000") == flat);
    // Across the antimeridian, split at -112.05: everything west of -112.1 or east of -112.05.
    const auto crossing = ids(collection, "-112.05,-90,-112.1,90");
    std::set<std::string> halves = ids(collection, "-112.05,-90,180,90");
    const auto west = ids(collection, "-180,-90,-112.1,90");
    halves.insert(west.begin(), west.end());
    CHECK(crossing == halves);
    CHECK(!crossing.empty());
    CHECK(crossing.size() < ids(collection, "-180,-90,180,90").size());
    for (const std::string bad : {"-112,34,-111,33", "-200,33,-111,34", "-112,33,181,34",
                                  "-112,-91,-111,34", "1,2,3", "1,2,3,4,5", "1,2,3,4,5,6,7"}) {
      const api::Response refused =
          f.call(http::verb::get, "/ogcapi/collections/" + collection + "/items?bbox=" + bad);
      INFO("bbox=" << bad);
      require_problem(refused, 400, "InvalidInput", "bbox");
    }
  }
}

}  // namespace sunroute::test
