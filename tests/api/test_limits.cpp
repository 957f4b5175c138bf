// Issue 14 over the API: a search's memory bound answered 422 TooBig with what to change, rho
// below the solvers' floor refused at every entry (solve, PATCH, upload, default_rho), a value
// stored before the floor routed instead of failing, and freed memory given back.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/api/api.hpp"
#include "server/api/memory.hpp"
#include "tests/api/api_fixture.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

const std::string kRoute =
    R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"dynamic"})";

// scripts/corridor.py in JSON: S, D 10 km apart and `places` places in 10 x 1 km.
json corridor_json(int places, const std::string& charging) {
  std::mt19937_64 bits(1);
  std::uniform_real_distribution<double> x(0, 10), y(0, 1), rho(0.1, 1);
  json nodes = json::array({{{"id", "S"}, {"x_km", 0}, {"y_km", 0.5}, {"rho", 1}},
                            {{"id", "D"}, {"x_km", 10}, {"y_km", 0.5}, {"rho", 1}}});
  for (int i = 0; i < places; ++i)
    nodes.push_back({{"id", "L" + std::to_string(i)},
                     {"x_km", x(bits)},
                     {"y_km", y(bits)},
                     {"rho", rho(bits)}});
  return {{"charging", charging}, {"source", "S"}, {"target", "D"}, {"nodes", nodes}};
}

// The first stop after the store on the sample city's dynamic route.
std::string first_stop(ApiFixture& f) {
  const json route = body_of(
      f.call(http::verb::post, "/api/v1/maps/" + std::to_string(f.city) + "/routes", kRoute));
  for (const auto& feature : route["features"])
    if (feature["properties"]["kind"] == "stop" && feature["properties"]["seq"] == 1)
      return feature["properties"]["place_id"];
  return "";
}

}  // namespace

TEST_CASE("a search over --search-memory answers 422 TooBig with what to change", "[limits]") {
  ApiFixture f;
  api::ApiConfig config;
  config.max_search_bytes = 64 << 10;  // 64 KiB: no search on these maps fits
  const api::Api small(f.database, config);
  auto call = [&](const std::string& target, const std::string& body) {
    return small(request_to(http::verb::post, target, body));
  };
  SECTION("solve: the time-dependent solver refuses before it builds its charge bound") {
    const auto answer = call("/api/v1/solve", corridor_json(2000, "dynamic").dump());
    require_problem(answer, 422, "TooBig");
    const std::string detail = body_of(answer)["detail"];
    CHECK_THAT(detail, Catch::Contains("memory bound of 1 MiB"));  // 64 KiB, rounded up
    CHECK_THAT(detail, Catch::Contains("2002 places"));
    CHECK_THAT(detail, Catch::Contains("a coarser time_step_min"));
    CHECK_THAT(detail, Catch::Contains("a larger reserve"));
    CHECK_THAT(detail, Catch::Contains("--search-memory"));
  }
  SECTION("solve: the static solver too") {
    require_problem(call("/api/v1/solve", corridor_json(2000, "static").dump()), 422, "TooBig");
  }
  SECTION("a route on a stored map") {
    require_problem(call("/api/v1/maps/" + std::to_string(f.city) + "/routes", kRoute), 422,
                    "TooBig");
  }
  SECTION("the default bound routes the same requests") {
    CHECK(f.call(http::verb::post, "/api/v1/solve", corridor_json(300, "dynamic").dump())
              .result_int() == 200);
  }
}

TEST_CASE("rho below the solvers' floor is refused at every entry", "[limits][rho]") {
  ApiFixture f;
  const std::string maps = "/api/v1/maps/" + std::to_string(f.city);
  for (const std::string rho : {"1e-308", "1e-12", "0.005"}) {
    CAPTURE(rho);
    SECTION("solve " + rho) {
      json instance = corridor_json(3, "dynamic");
      instance["nodes"][1]["rho"] = json::parse(rho);
      require_problem(f.call(http::verb::post, "/api/v1/solve", instance.dump()), 422,
                      "InvalidInput", "/nodes/1/rho");
    }
    SECTION("PATCH " + rho) {
      const auto answer =
          f.call(http::verb::patch, maps + "/landing-places/P0250", R"({"rho":)" + rho + "}");
      require_problem(answer, 422, "InvalidInput", "/rho");
      CHECK_THAT(body_of(answer)["detail"].get<std::string>(), Catch::Contains("[0.01, 1]"));
    }
    SECTION("upload " + rho) {
      const std::string geojson =
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":)"
          R"({"id":"P1","rho":)" +
          rho + R"(},"geometry":{"type":"Point","coordinates":[-112.07,33.45]}}]})";
      const auto answer =
          f.call(http::verb::post, "/api/v1/maps?name=low", geojson, "application/geo+json");
      require_problem(answer, 422, "InvalidInput");
      CHECK_THAT(body_of(answer)["pointer"].get<std::string>(), Catch::Contains("field rho"));
    }
    SECTION("default_rho " + rho) {
      const std::string geojson =
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":)"
          R"({"id":"P1"},"geometry":{"type":"Point","coordinates":[-112.07,33.45]}}]})";
      require_problem(f.call(http::verb::post, "/api/v1/maps?name=low&default_rho=" + rho, geojson,
                             "application/geo+json"),
                      400, "InvalidOptions", "default_rho");
    }
  }
  SECTION("the floor itself is accepted") {
    CHECK(
        f.call(http::verb::patch, maps + "/landing-places/P0250", R"({"rho":0.01})").result_int() ==
        200);
  }
}

TEST_CASE("a rho stored before the floor does not break later routes", "[limits][rho]") {
  // A database written before the floor may hold any rho in (0, 1] (its CHECK). The issue: after
  // a PATCH to 1e-308 every dynamic route through the place answered 500. Now the place is routed
  // at the floor (geo::build_instance logs it), and GET still shows what is stored.
  ApiFixture f;
  const std::string place = first_stop(f);
  REQUIRE(!place.empty());
  for (const double rho : {1e-308, 1e-12}) {
    CAPTURE(rho);
    db::PlacePatch patch;
    patch.rho = rho;
    REQUIRE(f.database.update_place(f.city, place, patch));
    const auto route =
        f.call(http::verb::post, "/api/v1/maps/" + std::to_string(f.city) + "/routes", kRoute);
    INFO(route.body());
    CHECK(route.result_int() == 201);
    CHECK(body_of(route)["totals"]["status"] == "ok");
  }
  const json places = body_of(
      f.call(http::verb::get, "/api/v1/maps/" + std::to_string(f.city) + "/landing-places"));
  bool found = false;
  for (const auto& feature : places["features"])
    if (feature["properties"]["id"] == place) {
      found = true;
      CHECK(feature["properties"]["rho"] == 1e-12);
    }
  CHECK(found);
}

namespace {

// The resident set of this process, in bytes (Linux).
std::uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace

TEST_CASE("freed heap above the threshold is given back to the system", "[limits][memory]") {
  // What the router does after every request (server/api/memory.hpp): many small blocks (a
  // search's per-place vectors), freed below a block still in use, stay resident in the arena
  // until malloc_trim hands their pages back. The issue: 3.5 GB still held 40 minutes later.
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < 200'000; ++i) {
    blocks.emplace_back(new char[1000]);
    std::memset(blocks.back().get(), i, 1000);
  }
  const auto pin = std::make_unique<char[]>(1000);  // above them: the arena's top cannot shrink
  pin[0] = 1;
  blocks.clear();
  const std::uint64_t before = resident_bytes();
  CHECK(api::give_back_memory(64 << 20) >= (64u << 20));
  const std::uint64_t after = resident_bytes();
  CAPTURE(before, after);
  CHECK(after + (100u << 20) < before);
  CHECK(api::give_back_memory(1u << 30) == 0);  // below the threshold: nothing to do
}

TEST_CASE("the give-back check runs once per period, for one thread of many", "[limits][memory]") {
  using namespace std::chrono_literals;
  api::Pacer pacer(250ms);
  const auto t0 = std::chrono::steady_clock::time_point{} + 1000h;
  CHECK(pacer.due(t0));  // the first call
  CHECK_FALSE(pacer.due(t0));
  CHECK_FALSE(pacer.due(t0 + 249ms));
  CHECK(pacer.due(t0 + 250ms));
  CHECK_FALSE(pacer.due(t0 + 300ms));
  CHECK(pacer.due(t0 + 10s));  // long after: due at once, and the period starts from there
  CHECK_FALSE(pacer.due(t0 + 10s + 100ms));
  // Eight threads asking at the same instant: exactly one is told to check.
  api::Pacer shared(1h);
  std::atomic<int> told{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&] {
      for (int k = 0; k < 1000; ++k)
        told += shared.due(t0 + std::chrono::milliseconds(k)) ? 1 : 0;
    });
  for (auto& thread : threads)
    thread.join();
  CHECK(told == 1);
}

}  // namespace sunroute::test
