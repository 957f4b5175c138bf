// The limits of one search (core/search_meter.hpp, issue 14 defect 3): every algorithm stops at
// its time limit, wherever it is (graph building, Dijkstra, the charge bound, label expansion,
// the certificate), and no search holds more memory than its bound.
#include <catch2/catch.hpp>

#include <chrono>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/registry.hpp"
#include "core/search_meter.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A dense corridor: 3,000 places in 10 x 1 km, about 900 neighbours each (2.7 million edges).
Instance dense(const std::string& model) {
  Instance instance = corridor(3000, 10);
  instance.charging_model = model;
  return instance;
}

}  // namespace

TEST_CASE("every algorithm stops at a time limit that is over before it starts", "[limits]") {
  // The meter reads the clock at its first check, so a limit of a nanosecond stops each search
  // at the first loop that can grow, whatever the map. Before, the static exact solver and the
  // Dijkstra baselines never looked at the clock, and the time-dependent solver only after its
  // charge bound had gone through every edge of the map.
  const std::vector<std::pair<std::string, std::string>> runs{
      {"exact", "static"},        {"exact", "kaplanis"},     {"goa", "static"},
      {"goa-unpruned", "static"}, {"heuristic", "kaplanis"}, {"dg-cta", "kaplanis"},
      {"cta", "static"},          {"d-dij", "static"},       {"w-dij", "kaplanis"}};
  for (const auto& [algorithm, model] : runs) {
    CAPTURE(algorithm, model);
    Instance instance = dense(model);
    instance.budget.time_limit_ms = 1e-6;
    const Plan plan = solve(instance, algorithm);
    CHECK(plan.status == Status::budget_exceeded);
    CHECK(plan.stops.empty());
    CHECK(plan.stats.expansions <= 1);  // stopped at its first check
    CHECK_FALSE(plan.stats.memory_exceeded);
    CHECK_THAT(plan.reason, Catch::Contains("time limit"));
  }
}

TEST_CASE("a limit that started earlier is shared: a late search stops at once", "[limits]") {
  // SearchBudget::started: the rounds of one request share its limit (geo::plan_route).
  Instance instance = dense("static");
  instance.budget.time_limit_ms = 1000;
  instance.budget.started = Clock::now() - std::chrono::seconds(2);
  const Plan plan = solve(instance, "exact");
  CHECK(plan.status == Status::budget_exceeded);
  CHECK(plan.stats.expansions <= 1);
}

TEST_CASE("a search on a large map returns within its limit plus a small bound", "[limits]") {
  // The case, smaller: the static exact solver ran 71.6 s on a 19,000-place corridor
  // against a 20 s limit, the dynamic one 253.8 s. Here 200 ms; the bound is generous for a
  // loaded test machine, far below what the searches take unlimited (seconds to minutes).
  for (const char* model : {"static", "kaplanis"}) {
    CAPTURE(model);
    Instance instance = dense(model);
    instance.budget.time_limit_ms = 200;
    const auto start = Clock::now();
    const Plan plan = solve(instance, "exact");
    CHECK(ms_since(start) < 200 + 2000);
    CHECK(plan.status == Status::budget_exceeded);
  }
}

TEST_CASE("a search over its memory bound stops before it allocates", "[limits]") {
  SECTION("time-dependent: the memory of every edge is asked for first") {
    // 2.7 million edges need about 43 MB for the graph's cache alone (the time grid's charge
    // bound about 450 MB): refused after counting them, holding only the graph's index.
    Instance instance = dense("kaplanis");
    instance.budget.max_bytes = 16 << 20;
    const Plan plan = solve(instance, "exact");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK(plan.stops.empty());
    CHECK(plan.stats.memory_exceeded);
    CHECK(plan.stats.peak_bytes <= instance.budget.max_bytes);
    CHECK_THAT(plan.reason, Catch::Contains("memory bound of 16 MiB"));
  }
  SECTION("static: the node table's growth is asked for before it doubles") {
    Instance instance = dense("static");
    instance.budget.max_bytes = 8 << 20;
    const Plan plan = solve(instance, "exact");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK(plan.stats.memory_exceeded);
    CHECK(plan.stats.peak_bytes <= instance.budget.max_bytes);
  }
  SECTION("labels: a fine step grows a column per step waited") {
    // Two legs at the finest step the time grid honours: the source waits 1,000 steps a minute,
    // so its column alone outgrows 4 MiB within a morning. The grid stops there and answers
    // W-Dij's plan, flagged, never more than the bound held. The sun ladder has no step: the
    // same query is exact within the bound.
    Instance instance = two_legs(0.2);
    instance.charging_model = "kaplanis";
    instance.time_step_min = kMinTimeStepMin;
    instance.budget.max_bytes = 4 << 20;
    const Graph graph(instance);
    const Plan plan = solve_exact_time_grid(graph, *make_charging_model(instance));
    CHECK(plan.status == Status::budget_exceeded);
    CHECK(plan.stats.memory_exceeded);
    CHECK(plan.stats.peak_bytes <= instance.budget.max_bytes);
    REQUIRE_FALSE(plan.stops.empty());
    require_valid(instance, plan);
    const Plan ladder = solve(instance, "exact");
    CHECK(ladder.status == Status::ok);
    CHECK(ladder.stats.peak_bytes <= instance.budget.max_bytes);
    CHECK(ladder.total_min <= plan.total_min + 1e-9);
  }
}

TEST_CASE("the meter reads the clock once every kCheckEvery units of work", "[limits]") {
  const Instance instance = two_legs();
  Instance over = instance;
  over.budget.time_limit_ms = 1e-6;
  const Graph graph(over);
  SearchMeter meter(graph);
  CHECK(meter.out_of_time(1));  // the first call reads the clock
  CHECK(meter.out_of_time(1));  // and it stays stopped
  const Graph relaxed(instance);
  SearchMeter fresh(relaxed);
  CHECK_FALSE(fresh.out_of_time(1));
  for (std::uint64_t i = 0; i < 10 * SearchMeter::kCheckEvery; ++i)
    CHECK_FALSE(fresh.out_of_time(1));
  CHECK(fresh.work() == 10 * SearchMeter::kCheckEvery + 1);
}

TEST_CASE("the graph counts the edges it caches and bounds them before it has any",
          "[limits][graph]") {
  const Instance instance = corridor(500, 5);
  const Graph graph(instance);
  const std::uint64_t index = graph.memory_bytes();
  std::uint64_t edges = 0, counted = 0;
  for (PlaceIndex p = 0; p < graph.size(); ++p)
    counted += graph.count_out_edges(p);
  CHECK(graph.memory_bytes() == index);  // counting caches nothing
  for (PlaceIndex p = 0; p < graph.size(); ++p)
    edges += graph.out_edges(p).size();
  CHECK(edges == counted);
  CHECK(graph.memory_bytes() >= index + edges * sizeof(Edge));
  CHECK(graph.edges_upper_bound() >= edges);
}

}  // namespace sunroute::test
