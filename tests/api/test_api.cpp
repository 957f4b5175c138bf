// The REST API v1 called as a function (server/api/api.hpp): every endpoint, its errors as
// RFC 9457 problems, CORS, and what the store keeps.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "geo/import.hpp"
#include "server/api/api.hpp"
#include "server/io/map_json.hpp"
#include "tests/api/api_fixture.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

struct Fixture : ApiFixture {
  std::string maps(const std::string& rest = "") const {
    return "/api/v1/maps/" + std::to_string(city) + rest;
  }
};

const std::string kRoute =
    R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"dynamic"})";

}  // namespace

TEST_CASE("health, info and metrics") {
  const Fixture f;
  CHECK(body_of(f.call(http::verb::get, "/health"))["database"] == "ok");
  const json info = body_of(f.call(http::verb::get, "/api/v1/info"));
  CHECK(info["maps"].size() == 1);
  CHECK(info["charging_models"] == json({"static", "kaplanis", "solar-position"}));
  CHECK(info["algorithms"].size() >= 8);
  f.api.observe(api::Request{http::verb::get, "/api/v1/info", 11},
                f.call(http::verb::get, "/api/v1/info"), std::chrono::microseconds(1500));
  const std::string metrics = f.call(http::verb::get, "/metrics").body();
  CHECK_THAT(metrics, Catch::Contains(
                          R"(sunroute_http_requests_total{route="/api/v1/info",status="200"} 1)"));
}

TEST_CASE("reads go on the quick lane, searches, uploads and writes on the work lane") {
  const Fixture f;
  using ::sunroute::http::Lane;
  auto lane = [&f](http::verb method, const std::string& target) {
    return f.api.lane(api::Request{method, target, 11}.base());
  };
  for (const char* read : {"/health", "/metrics", "/", "/web/app.js", "/api/v1/maps",
                           "/ogcapi/collections/map-1-route-stops/items"})
    CHECK(lane(http::verb::get, read) == Lane::quick);
  CHECK(lane(http::verb::head, "/health") == Lane::quick);
  CHECK(lane(http::verb::options, "/api/v1/solve") == Lane::quick);
  CHECK(lane(http::verb::post, "/api/v1/solve") == Lane::work);
  CHECK(lane(http::verb::post, f.maps("/routes")) == Lane::work);
  CHECK(lane(http::verb::post, "/api/v1/maps") == Lane::work);
  CHECK(lane(http::verb::patch, f.maps("/landing-places/P0001")) == Lane::work);
  CHECK(lane(http::verb::delete_, f.maps()) == Lane::work);
}

TEST_CASE("unknown paths, wrong methods and preflights, and CORS on every answer") {
  const Fixture f;
  require_problem(f.call(http::verb::get, "/api/v1/nothing"), 404, "NotFound");
  const auto wrong = f.call(http::verb::put, "/api/v1/maps");
  require_problem(wrong, 405, "MethodNotAllowed");
  CHECK(wrong[http::field::allow] == "GET, POST, OPTIONS");
  const auto preflight = f.call(http::verb::options, f.maps("/routes"));
  CHECK(preflight.result_int() == 204);
  CHECK(preflight[http::field::access_control_allow_origin] == "*");
  CHECK(preflight[http::field::access_control_allow_methods] == "GET, POST, OPTIONS");
  require_problem(f.call(http::verb::get, "/api/v1/maps/abc"), 404, "NotFound");
}

TEST_CASE("POST /api/v1/solve answers like sunroute solve") {
  const Fixture f;
  const auto ok = f.call(http::verb::post, "/api/v1/solve",
                         read_file(std::string(SUNROUTE_DATA_DIR) + "/sample-instance.json"));
  REQUIRE(ok.result_int() == 200);
  CHECK(body_of(ok)["status"] == "ok");
  require_problem(f.call(http::verb::post, "/api/v1/solve", "{"), 400, "InvalidInput");
  require_problem(
      f.call(http::verb::post, "/api/v1/solve",
             R"({"nodes":[{"id":"A","x_km":0,"y_km":0,"rho":2}],"source":"A","target":"A"})"),
      422, "InvalidInput", "/nodes/0/rho");
}

TEST_CASE("maps: upload each format, list, read layers, delete") {
  const Fixture f;
  struct Upload {
    std::string file, type, query;
  };
  const std::vector<Upload> uploads{
      {"geojson/landing_places.geojson", "application/geo+json", ""},
      {"csv/landing_places.csv", "text/csv", ""},
      {"phoenix.gpkg", "application/geopackage+sqlite3", ""},
      {"phoenix.gpkg", "application/octet-stream", "?format=gpkg&name=again"},
  };
  for (const Upload& upload : uploads) {
    INFO(upload.file);
    const auto created = f.call(http::verb::post, "/api/v1/maps" + upload.query,
                                read_file(sample_city(upload.file)), upload.type);
    REQUIRE(created.result_int() == 201);
    const json summary = body_of(created);
    CHECK(summary["places"] == 465);
    CHECK(created[http::field::location] ==
          "/api/v1/maps/" + std::to_string(summary["id"].get<int>()));
  }
  const json listed = body_of(f.call(http::verb::get, "/api/v1/maps"));
  CHECK(listed["maps"].size() == 5);
  const json places = body_of(f.call(http::verb::get, f.maps("/landing-places")));
  CHECK(places["type"] == "FeatureCollection");
  CHECK(places["features"].size() == 465);
  CHECK(body_of(f.call(http::verb::get, f.maps("/regions")))["features"].size() == 15);
  CHECK(f.call(http::verb::delete_, "/api/v1/maps/2").result_int() == 204);
  require_problem(f.call(http::verb::get, "/api/v1/maps/2"), 404, "NotFound");
  require_problem(f.call(http::verb::delete_, "/api/v1/maps/2"), 404, "NotFound");
}

TEST_CASE("bad uploads answer problems and store nothing") {
  const Fixture f;
  require_problem(f.call(http::verb::post, "/api/v1/maps", "x", "image/png"), 415, "Unsupported");
  require_problem(f.call(http::verb::post, "/api/v1/maps", "PK not a zip", "application/zip"), 400,
                  "InvalidInput");
  const std::string bad = point_collection({{"\"id\":\"P1\",\"rho\":3", kPhoenix}});
  const auto answer =
      f.call(http::verb::post, "/api/v1/maps?name=bad", bad, "application/geo+json");
  require_problem(answer, 422, "InvalidInput", "bad.geojson, layer bad, feature 0, field rho");
  // A VRT (which could open other files) named .geojson is not read as anything but GeoJSON.
  require_problem(f.call(http::verb::post, "/api/v1/maps",
                         "<OGRVRTDataSource><OGRVRTLayer name=\"x\"><SrcDataSource>/etc/passwd"
                         "</SrcDataSource></OGRVRTLayer></OGRVRTDataSource>",
                         "application/geo+json"),
                  400, "InvalidInput");
  CHECK(body_of(f.call(http::verb::get, "/api/v1/maps"))["maps"].size() == 1);
}

TEST_CASE("routes: plan, store, download every format, compare") {
  const Fixture f;
  const auto created = f.call(http::verb::post, f.maps("/routes"), kRoute);
  REQUIRE(created.result_int() == 201);
  CHECK(created[http::field::content_type] == "application/geo+json");
  const std::string location(created[http::field::location]);
  CHECK(location == "/api/v1/routes/1");
  const json route = body_of(created);
  CHECK(route["totals"]["status"] == "ok");
  CHECK(route["request"]["charging_model"] == "kaplanis");
  // The stored route is the same document.
  CHECK(body_of(f.call(http::verb::get, location)) == route);
  const std::vector<std::pair<std::string, std::string>> formats{
      {"gpkg", "application/geopackage+sqlite3"},
      {"kml", "application/vnd.google-earth.kml+xml"},
      {"gpx", "application/gpx+xml"},
      {"shp", "application/zip"},
      {"plan", "application/json"}};
  for (const auto& [format, type] : formats) {
    INFO(format);
    const auto download = f.call(http::verb::get, location + "?f=" + format);
    REQUIRE(download.result_int() == 200);
    CHECK(download[http::field::content_type] == type);
    CHECK_THAT(std::string(download[http::field::content_disposition]),
               Catch::Contains("filename=\"route-1."));
  }
  require_problem(f.call(http::verb::get, location + "?f=pdf"), 400, "InvalidOptions", "f");
  CHECK(body_of(f.call(http::verb::get, f.maps("/routes")))["routes"].size() == 1);

  const json compared = body_of(f.call(
      http::verb::post, f.maps("/routes/compare"),
      R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"dynamic","algorithms":["exact","dg-cta","cta","w-dij"]})"));
  REQUIRE(compared["results"].size() == 4);
  const double exact = compared["results"][0]["totals"]["total_min"].get<double>();
  for (const auto& result : compared["results"])
    if (result["totals"]["status"] == "ok")
      CHECK(exact <= result["totals"]["total_min"].get<double>() + 1e-6);
}

TEST_CASE("the route list is paged: limit, offset and total") {
  const Fixture f;
  const std::string static_route =
      R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"static"})";
  for (int i = 0; i < 5; ++i)
    REQUIRE(f.call(http::verb::post, f.maps("/routes"), static_route).result_int() == 201);
  const auto ids = [](const json& page) {
    std::vector<int> out;
    for (const json& r : page["routes"])
      out.push_back(r["id"].get<int>());
    return out;
  };
  const json all = body_of(f.call(http::verb::get, f.maps("/routes")));
  CHECK(all["total"] == 5);
  CHECK(all["offset"] == 0);
  CHECK(ids(all) == std::vector<int>{1, 2, 3, 4, 5});
  const json page = body_of(f.call(http::verb::get, f.maps("/routes?limit=2&offset=1")));
  CHECK(page["total"] == 5);
  CHECK(page["offset"] == 1);
  CHECK(ids(page) == std::vector<int>{2, 3});
  CHECK(body_of(f.call(http::verb::get, f.maps("/routes?offset=9")))["routes"].empty());
  for (const char* bad : {"limit=-1", "limit=10001", "limit=two", "offset=1.5"})
    require_problem(f.call(http::verb::get, f.maps(std::string("/routes?") + bad)), 400,
                    "InvalidOptions", std::string(bad).substr(0, std::string(bad).find('=')));
}

TEST_CASE("route requests are checked field by field") {
  const Fixture f;
  auto post = [&f](const std::string& body) {
    return f.call(http::verb::post, f.maps("/routes"), body);
  };
  require_problem(post(R"({"to":"P0250","depart":"2026-06-21T08:00"})"), 400, "InvalidInput",
                  "/from");
  require_problem(post(R"({"from":"S01","to":"P9999","depart":"2026-06-21T08:00"})"), 404,
                  "NotFound", "/to");
  require_problem(post(R"({"from":"S01","to":"P0250","depart":"noon"})"), 422, "InvalidInput",
                  "/depart");
  require_problem(post(R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00","colour":1})"),
                  400, "InvalidInput", "/colour");
  require_problem(
      post(
          R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00","charging":"dynamic","algorithm":"goa"})"),
      422, "InvalidInput", "/algorithm");
  require_problem(post(R"({"from":"S01","to":[-112.07, 95],"depart":"2026-06-21T08:00"})"), 422,
                  "InvalidInput", "/to");
  // A point 30 km away from every place: no route, said as such.
  require_problem(post(R"({"from":"S01","to":[-112.5, 33.45],"depart":"2026-06-21T08:00"})"), 422,
                  "NoRoute");
  // A point near the city is routed to.
  const auto to_point = post(R"({"from":"S01","to":[-112.05, 33.47],"depart":"2026-06-21T08:00"})");
  CHECK(to_point.result_int() == 201);
  // A key twice: refused, not the last one taken.
  require_problem(post(R"({"from":"S01","from":"P0001","to":"P0250","depart":"2026-06-21T08:00"})"),
                  400, "InvalidInput", "/from");
  // JSON is UTF-8: another charset is refused, utf-8 in any spelling is taken.
  const std::string body = R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00"})";
  require_problem(
      f.call(http::verb::post, f.maps("/routes"), body, "application/json; charset=utf-16"), 415,
      "Unsupported");
  CHECK(f.call(http::verb::post, f.maps("/routes"), body, "application/json; charset=\"UTF-8\"")
            .result_int() == 201);
}

TEST_CASE("PATCH a landing place: routes avoid it while it is closed") {
  const Fixture f;
  const json before = body_of(f.call(http::verb::post, f.maps("/routes"), kRoute));
  std::string first;
  for (const auto& feature : before["features"])
    if (feature["properties"]["kind"] == "stop" && feature["properties"]["seq"] == 1)
      first = feature["properties"]["place_id"];
  REQUIRE(!first.empty());
  const auto patched =
      f.call(http::verb::patch, f.maps("/landing-places/" + first),
             R"({"closed":[{"from":"2026-06-21T00:00","to":"2026-06-23T00:00"}],"capacity":3})");
  REQUIRE(patched.result_int() == 200);
  CHECK(body_of(patched)["capacity"] == 3);
  CHECK(body_of(patched)["closed"][0]["from"] == "2026-06-21T07:00:00Z");
  const json after = body_of(f.call(http::verb::post, f.maps("/routes"), kRoute));
  // The exact solver honours the closure itself: nothing left out, and the place is used, if
  // at all, only after it reopens (ISO 8601 UTC texts compare as times).
  CHECK(after["totals"]["left_out_closed"] == json::array());
  for (const auto& feature : after["features"])
    if (feature["properties"]["kind"] == "stop" && feature["properties"]["place_id"] == first)
      CHECK(feature["properties"]["arrival"].get<std::string>() >= "2026-06-23T07:00:00Z");
  CHECK(after["totals"]["total_min"].get<double>() >= before["totals"]["total_min"].get<double>());
  require_problem(f.call(http::verb::patch, f.maps("/landing-places/NOPE"), R"({"rho":0.5})"), 404,
                  "NotFound");
  require_problem(f.call(http::verb::patch, f.maps("/landing-places/" + first), R"({"rho":0})"),
                  422, "InvalidInput", "/rho");
  require_problem(f.call(http::verb::patch, f.maps("/landing-places/" + first), R"({"height":3})"),
                  400, "InvalidInput", "/height");
}

}  // namespace sunroute::test
