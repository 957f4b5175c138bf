// `sunroute solve` as a function of (arguments, streams): exit status, stdout and stderr.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/validator.hpp"
#include "server/cli/commands.hpp"
#include "server/io/instance_json.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;

const std::string kSample = std::string(SUNROUTE_DATA_DIR) + "/sample-instance.json";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);)
    lines.push_back(line);
  return lines;
}

const char* kTiny = R"({"source": "S", "target": "D", "nodes": [
  {"id": "S", "x_km": 0, "y_km": 0, "rho": 1}, {"id": "A", "x_km": 1.2, "y_km": 0, "rho": 0.5},
  {"id": "D", "x_km": 2.4, "y_km": 0, "rho": 1}]})";

}  // namespace

TEST_CASE("solve on the sample instance prints a plan that replays", "[cli]") {
  const Run run = run_solve({"--instance", kSample});
  REQUIRE(run.status == 0);
  REQUIRE(run.err.empty());
  const json result = json::parse(run.out);
  CHECK(result.at("status") == "ok");
  CHECK(result.at("algorithm") == "exact");
  CHECK(result.at("stops").front().at("id") == "S");
  CHECK(result.at("stops").back().at("id") == "D");

  // The printed numbers are the core's, and they replay.
  std::ifstream file(kSample);
  const io::SolveRequest request = io::read_solve_request(json::parse(file));
  const Plan plan = sunroute::solve(request.instance, "exact");
  CHECK(result.at("total_min").get<double>() == Approx(plan.total_min));
  CHECK(result.at("stops").size() == plan.stops.size());
  const auto charging = make_charging_model(request.instance);
  CHECK(validate_plan(request.instance, *charging, plan).empty());
  double charge = 0;
  for (const json& stop : result.at("stops"))
    charge += stop.at("charge_min").get<double>();
  CHECK(charge == Approx(result.at("charge_min").get<double>()));
}

TEST_CASE("solve reads standard input with --instance -", "[cli]") {
  // S -> A 1.2 km (20 min, lands with 0.2); A has rho 0.5 and nothing better ahead, so it charges
  // just enough for A -> D: 0.8 - 0.2 = 0.6 of the battery, 0.6 * 234.99 / 0.5 = 281.988 min;
  // A -> D 20 min. Total 321.988 min.
  const Run run = run_solve({"--instance", "-"}, kTiny);
  REQUIRE(run.status == 0);
  const json result = json::parse(run.out);
  CHECK(result.at("path") == json({"S", "A", "D"}));
  CHECK(result.at("total_min").get<double>() == Approx(321.988));
  CHECK(result.at("stops")[1].at("charge_min").get<double>() == Approx(281.988));
  CHECK(result.at("stops")[1].at("energy_in").get<double>() == Approx(0.2));
  CHECK(result.at("stops")[1].at("energy_out").get<double>() == Approx(0.8));
}

TEST_CASE("options --algorithm and --path override the instance", "[cli]") {
  const Run run = run_solve({"-i", "-", "--algorithm", "cta", "--path", "S,A,D"}, kTiny);
  REQUIRE(run.status == 0);
  const json result = json::parse(run.out);
  CHECK(result.at("algorithm") == "cta");
  CHECK(result.at("path") == json({"S", "A", "D"}));

  const Run bad = run_solve({"-i", "-", "--algorithm", "fastest"}, kTiny);
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  const json error = json::parse(bad.err);
  CHECK(error.at("code") == "unknown_algorithm");
  CHECK(error.at("pointer") == "--algorithm");

  const Run bad_path = run_solve({"-i", "-", "-a", "cta", "--path", "S,B,D"}, kTiny);
  CHECK(bad_path.status == 2);
  CHECK(json::parse(bad_path.err).at("pointer") == "/path/1");
}

TEST_CASE("bad input gives exit status 2 and one JSON object on stderr", "[cli][errors]") {
  const Run not_json = run_solve({"-i", "-"}, "{\"source\": ");
  CHECK(not_json.status == 2);
  CHECK(not_json.out.empty());
  REQUIRE(lines_of(not_json.err).size() == 1);
  const json error = json::parse(not_json.err);
  CHECK(error.at("code") == "invalid_json");
  CHECK(error.contains("message"));
  CHECK(error.contains("pointer"));

  const Run missing = run_solve({"-i", "/nonexistent/instance.json"});
  CHECK(missing.status == 2);
  CHECK(json::parse(missing.err).at("code") == "io_error");

  const Run no_instance = run_solve({});
  CHECK(no_instance.status == 2);
  CHECK(json::parse(no_instance.err).at("code") == "invalid_argument");

  const Run unknown_option = run_solve({"-i", "-", "--fast"}, kTiny);
  CHECK(unknown_option.status == 2);
  CHECK(json::parse(unknown_option.err).at("code") == "invalid_argument");
}

TEST_CASE("the search memory bound of solve: over it search_too_big, exit status 2",
          "[cli][limits]") {
  // A dense corridor (1,000 places in 5 x 1 km, 300,000 edges), time-dependent, against a
  // bound of 1 MiB: refused before the charge bound is built, with what to change.
  json instance = {{"charging", "dynamic"},
                   {"source", "S"},
                   {"target", "D"},
                   {"params", {{"time_limit_ms", 2000}}}};
  instance["nodes"] = json::array({{{"id", "S"}, {"x_km", 0}, {"y_km", 0.5}, {"rho", 1}},
                                   {{"id", "D"}, {"x_km", 5}, {"y_km", 0.5}, {"rho", 1}}});
  for (int i = 0; i < 1000; ++i)
    instance["nodes"].push_back({{"id", "L" + std::to_string(i)},
                                 {"x_km", (i % 100) * 0.05},
                                 {"y_km", (i / 100) * 0.1},
                                 {"rho", 0.5}});
  const Run small = run_solve({"-i", "-", "--search-memory", "1"}, instance.dump());
  CHECK(small.status == 2);
  CHECK(small.out.empty());
  const json error = json::parse(small.err);
  CHECK(error.at("code") == "search_too_big");
  CHECK_THAT(error.at("message").get<std::string>(), Catch::Contains("--search-memory"));
  CHECK(run_solve({"-i", "-"}, instance.dump()).status == 0);  // the default bound: 1 GiB
  // Far below anything: refused before the search allocates.
  const Run tiny = run_solve({"-i", "-", "--search-memory", "0.01"}, instance.dump());
  CHECK(tiny.status == 2);
  CHECK(json::parse(tiny.err).at("code") == "invalid_argument");
  // The step the solver cannot honour is refused, at its pointer.
  instance["time_step_min"] = 1e-9;
  const Run fine = run_solve({"-i", "-"}, instance.dump());
  CHECK(fine.status == 2);
  CHECK(json::parse(fine.err).at("pointer") == "/time_step_min");
}

TEST_CASE("no route is an answer, not an error", "[cli]") {
  const Run run = run_solve({"-i", "-"}, R"({"source": "S", "target": "D", "nodes": [
    {"id": "S", "x_km": 0, "y_km": 0, "rho": 1}, {"id": "D", "x_km": 5, "y_km": 0, "rho": 1}]})");
  CHECK(run.status == 0);
  const json result = json::parse(run.out);
  CHECK(result.at("status") == "no_route");
  CHECK_FALSE(result.at("reason").get<std::string>().empty());
  CHECK(result.at("stops").empty());
}

TEST_CASE("batch mode answers line by line and goes on after a bad line", "[cli]") {
  json tiny = json::parse(kTiny);
  json other = tiny;
  other["algorithm"] = "d-dij";
  const std::string input = tiny.dump() + "\n{not json}\n" + other.dump() + "\n";
  const Run run = run_solve({"-i", "-", "--batch"}, input);
  CHECK(run.status == 2);  // some line was bad
  const auto lines = lines_of(run.out);
  REQUIRE(lines.size() == 3);
  CHECK(json::parse(lines[0]).at("status") == "ok");
  const json error = json::parse(lines[1]);
  CHECK(error.at("status") == "error");
  CHECK(error.at("line") == 2);
  CHECK(error.at("error").at("code") == "invalid_json");
  CHECK(json::parse(lines[2]).at("algorithm") == "d-dij");

  const Run clean = run_solve({"-i", "-", "--batch"}, tiny.dump() + "\n" + tiny.dump() + "\n");
  CHECK(clean.status == 0);
  CHECK(lines_of(clean.out).size() == 2);
}

TEST_CASE("the main command dispatches and explains itself", "[cli]") {
  std::istringstream in;
  std::ostringstream out, err;
  CHECK(cli::main_command({"frobnicate"}, in, out, err) == 2);
  CHECK(err.str().find("unknown command") != std::string::npos);
  CHECK(cli::main_command({"--help"}, in, out, err) == 0);
  CHECK(out.str().find("solve") != std::string::npos);
}

TEST_CASE("experiment --quick writes sane CSVs for figures 10, 11 and 12", "[cli][experiment]") {
  const TempDir dir;
  const std::filesystem::path folder = dir.path("experiment");
  std::ostringstream out, err;
  REQUIRE(cli::experiment_command({"--quick", "--out", folder.string()}, out, err) == 0);

  auto read_rows = [](const std::filesystem::path& file) {
    std::ifstream in(file);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> cells;
      std::istringstream split(line);
      for (std::string cell; std::getline(split, cell, ',');)
        cells.push_back(cell);
      rows.push_back(cells);
    }
    return rows;
  };
  const auto ten = read_rows(folder / "figure10.csv");
  REQUIRE(ten.size() == 1 + 3 * 4);  // header, 3 MCE values x (goa, exact) x (d-dij, w-dij)
  CHECK(ten[0] == std::vector<std::string>{"places", "mce", "maps", "no_route",
                                           "goa_budget_exceeded", "algorithm", "baseline",
                                           "mean_saved_pct", "median_saved_pct", "max_saved_pct",
                                           "optimal_share"});
  std::map<std::string, double> mean_saved;  // "mce/algorithm/baseline" -> mean
  for (std::size_t r = 1; r < ten.size(); ++r) {
    const auto& row = ten[r];
    INFO(ten[r][1] << " " << row[5] << " over " << row[6]);
    CHECK(std::stoi(row[3]) < std::stoi(row[2]));  // some maps have a route
    for (int c : {7, 8, 9}) {
      CHECK(std::stod(row[c]) >= -1e-9);  // exact and goa never lose to a baseline
      CHECK(std::stod(row[c]) < 100);
    }
    if (row[5] == "exact") CHECK(std::stod(row[10]) == 1.0);
    mean_saved[row[1] + "/" + row[5] + "/" + row[6]] = std::stod(row[7]);
  }
  for (const std::string mce : {"0.1", "0.5", "0.9"})
    for (const std::string baseline : {"d-dij", "w-dij"})
      CHECK(mean_saved[mce + "/exact/" + baseline] >=
            mean_saved[mce + "/goa/" + baseline] - 1e-9);  // exact is never worse than goa

  const auto eleven = read_rows(folder / "figure11.csv");
  REQUIRE(eleven.size() == 2);
  CHECK(eleven[0][4] == "median_ratio_unpruned_goa");
  CHECK(std::stod(eleven[1][4]) > 1.0);  // pruning pays at 40 places
  const auto twelve = read_rows(folder / "figure12.csv");
  REQUIRE(twelve.size() > 1);
  CHECK(twelve[0][4] == "algorithm");
  CHECK(twelve[0][11] == "reaches_exact_share");
  for (std::size_t r = 1; r < twelve.size(); ++r) {
    const auto& row = twelve[r];
    INFO(row[1] << " " << row[4] << " over " << row[5]);
    if (row[4] == "exact") {
      CHECK(std::stod(row[8]) >= -1e-6);  // exact is never worse than any algorithm
      CHECK(std::stod(row[11]) == 1.0);
    }
    CHECK(std::stod(row[10]) < 100);
  }
  // One PNG per figure, drawn by gnuplot (installed by the README's commands).
  for (const char* name : {"figure10.png", "figure11.png", "figure12.png"}) {
    INFO(name << ": " << err.str());
    std::ifstream png(folder / name, std::ios::binary);
    std::string magic(8, '\0');
    REQUIRE(png.read(magic.data(), 8));
    CHECK(magic == std::string("\x89PNG\r\n\x1a\n", 8));
  }

  std::ostringstream bad_out, bad_err;
  CHECK(cli::experiment_command({"--figure", "13"}, bad_out, bad_err) == 2);
}

TEST_CASE("bench --fleet plans a small day with both planners and the certified baseline",
          "[cli][bench]") {
  std::ostringstream out, err;
  const int status = cli::bench_command({"--fleet", "--missions", "40"}, out, err);
  INFO(out.str() << err.str());
  REQUIRE(status == 0);
  const std::vector<std::string> lines = lines_of(out.str());
  // Three rows of 40 missions each: planned + undeliverable = 40, none over capacity.
  int rows = 0;
  for (const std::string& line : lines) {
    if (line.rfind("| prioritized", 0) != 0 && line.rfind("| rank", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream cut(line);
    for (std::string cell; std::getline(cut, cell, '|');)
      cells.push_back(cell);
    REQUIRE(cells.size() >= 11);  // "" then 10 columns
    CHECK(std::stoi(cells[5]) + std::stoi(cells[7]) == 40);
    CHECK(std::stoi(cells[8]) == 0);
    ++rows;
  }
  CHECK(rows == 3);
  CHECK(out.str().find("plans the same") != std::string::npos);

  std::ostringstream none_out, none_err;
  CHECK(cli::bench_command({"--fleet", "--missions", "0"}, none_out, none_err) == 2);
  CHECK(none_err.str().find("--missions") != std::string::npos);
}

}  // namespace sunroute::test
