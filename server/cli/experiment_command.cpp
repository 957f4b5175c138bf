// `sunroute experiment`: the paper's experiments of Section 8 on seeded random maps, one CSV per
// figure. Figure 10: the mission time saved (Equation 28) by goa and by exact over the two
// Dijkstra baselines, static charging. Figure 11: ER_pruning = goa-unpruned's running time over
// goa's as maps grow, with exact's beside them. Figure 12: the dynamic algorithms. Maps run on
// all cores; a progress line goes to standard error.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/dg_cta.hpp"
#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/generator.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

struct Settings {
  std::uint32_t maps;
  std::uint64_t seed;
  std::vector<std::uint32_t> sizes;
  std::vector<double> mces;
  std::filesystem::path out;
  unsigned threads;
};

// One map's answers: each algorithm's status, mission time and running time.
struct Outcome {
  Status status = Status::no_route;
  Minutes total = 0;
  double ms = 0;
};
using MapResult = std::vector<Outcome>;  // in the order of the figure's algorithm list

Outcome run(const Instance& instance, std::string_view algorithm) {
  const auto started = std::chrono::steady_clock::now();
  const Plan plan = solve(instance, algorithm);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return {plan.status, plan.total_min, ms};
}

// Runs `job(i)` for i in [0, count) on `threads` threads, printing progress to `err`.
template <typename Job>
void parallel(std::size_t count, unsigned threads, const std::string& label, std::ostream& err,
              const Job& job) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      job(i);
      const std::size_t finished = ++done;
      if (finished % 16 == 0 || finished == count) {
        const std::lock_guard lock(print);
        err << "\r" << label << ": " << finished << "/" << count << " maps" << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::max(1u, threads); ++t)
    pool.emplace_back(worker);
  for (std::thread& thread : pool)
    thread.join();
  err << "\n";
}

Instance map_for(const Settings& settings, std::uint32_t places, double mce, std::uint32_t index) {
  // Every (places, mce, index) has its own seed, so a point does not depend on the others.
  const std::uint64_t seed = settings.seed * 1'000'003 + places * 1009 +
                             static_cast<std::uint64_t>(std::lround(mce * 100)) * 7919 + index;
  Instance instance = paper_map({.side_km = 7,
                                 .landing_places = places,
                                 .min_efficiency = mce,
                                 .seed = seed,
                                 .monotone = true});  // Assumption 3.2.1, as in the paper
  instance.budget.time_limit_ms = 5000;               // goa-unpruned: a bounded lower bound
  return instance;
}

// For every (places, MCE) point: evaluates `per_map` on each of its maps, in parallel, then hands
// the point's results, in map order, to `per_point`.
template <typename Result, typename PerMap, typename PerPoint>
void for_each_point(const Settings& settings, const std::string& figure, std::ostream& err,
                    const PerMap& per_map, const PerPoint& per_point) {
  for (std::uint32_t places : settings.sizes) {
    for (double mce : settings.mces) {
      std::vector<Result> results(settings.maps);
      std::ostringstream label;
      label << figure << ", " << places << " places, MCE " << mce;
      parallel(settings.maps, settings.threads, label.str(), err, [&](std::size_t i) {
        results[i] = per_map(map_for(settings, places, mce, static_cast<std::uint32_t>(i)));
      });
      per_point(places, mce, results);
    }
  }
}

struct Summary {
  double mean = 0, median = 0, max = 0;
  std::size_t count = 0;
};

Summary summarize(std::vector<double> values) {
  Summary summary;
  summary.count = values.size();
  if (values.empty()) return summary;
  std::sort(values.begin(), values.end());
  for (double value : values)
    summary.mean += value;
  summary.mean /= static_cast<double>(values.size());
  const std::size_t mid = values.size() / 2;
  summary.median = values.size() % 2 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
  summary.max = values.back();
  return summary;
}

bool same_time(Minutes a, Minutes b) {
  return std::abs(a - b) <= 1e-6 * std::max(1.0, b);
}

// Figure 10: Equation 28, Ef = (T_dij - T_alg) / T_dij, in percent, per (places, MCE).
void figure_10(const Settings& settings, std::ostream& err) {
  const std::vector<std::string> names{"d-dij", "w-dij", "goa", "exact"};
  std::ofstream csv(settings.out / "figure10.csv");
  csv << "places,mce,maps,no_route,goa_budget_exceeded,algorithm,baseline,mean_saved_pct,"
         "median_saved_pct,max_saved_pct,optimal_share\n";
  auto per_map = [&](const Instance& instance) {
    MapResult result;
    for (const std::string& name : names)
      result.push_back(run(instance, name));
    return result;
  };
  auto per_point = [&](std::uint32_t places, double mce, const std::vector<MapResult>& results) {
    std::size_t no_route = 0, budget = 0;
    for (const MapResult& result : results) {
      no_route += result[3].status == Status::no_route;
      budget += result[2].status == Status::budget_exceeded;
    }
    for (std::size_t algorithm : {2u, 3u}) {
      for (std::size_t baseline : {0u, 1u}) {
        std::vector<double> saved;
        std::size_t optimal = 0;
        for (const MapResult& result : results) {
          if (result[3].status != Status::ok) continue;  // no route: counted above
          const Minutes dij = result[baseline].total, mine = result[algorithm].total;
          saved.push_back(100 * (dij - mine) / dij);
          optimal += same_time(mine, result[3].total);
        }
        const Summary summary = summarize(saved);
        csv << places << "," << mce << "," << settings.maps << "," << no_route << "," << budget
            << "," << names[algorithm] << "," << names[baseline] << "," << summary.mean << ","
            << summary.median << "," << summary.max << ","
            << (summary.count ? static_cast<double>(optimal) / summary.count : 0.0) << "\n";
      }
    }
  };
  for_each_point<MapResult>(settings, "figure 10", err, per_map, per_point);
}

// Figure 11: ER_pruning = T_running(unpruned) / T_running(pruned), per number of places, at the
// paper's hardest MCE (0.1). A goa-unpruned run stopped by its budget makes the ratio a lower
// bound; the CSV says how many did.
void figure_11(const Settings& settings, std::ostream& err) {
  const std::vector<std::string> names{"goa-unpruned", "goa", "exact"};
  std::ofstream csv(settings.out / "figure11.csv");
  csv << "places,maps,no_route,unpruned_at_budget,median_ratio_unpruned_goa,"
         "mean_ratio_unpruned_goa,median_ratio_goa_exact,median_ms_unpruned,median_ms_goa,"
         "median_ms_exact,ratio_is_lower_bound\n";
  for (std::uint32_t places : settings.sizes) {
    std::vector<MapResult> results(settings.maps);
    // One map at a time per core, so that the running times do not compete with each other.
    parallel(settings.maps, 1, "figure 11, " + std::to_string(places) + " places", err,
             [&](std::size_t i) {
               const Instance instance =
                   map_for(settings, places, 0.1, static_cast<std::uint32_t>(i));
               for (const std::string& name : names)
                 results[i].push_back(run(instance, name));
             });
    std::size_t no_route = 0, at_budget = 0;
    std::vector<double> ratio, goa_exact, unpruned_ms, goa_ms, exact_ms;
    for (const MapResult& result : results) {
      if (result[2].status != Status::ok) {
        ++no_route;
        continue;
      }
      at_budget += result[0].status == Status::budget_exceeded;
      ratio.push_back(result[0].ms / result[1].ms);
      goa_exact.push_back(result[1].ms / result[2].ms);
      unpruned_ms.push_back(result[0].ms);
      goa_ms.push_back(result[1].ms);
      exact_ms.push_back(result[2].ms);
    }
    csv << places << "," << settings.maps << "," << no_route << "," << at_budget << ","
        << summarize(ratio).median << "," << summarize(ratio).mean << ","
        << summarize(goa_exact).median << "," << summarize(unpruned_ms).median << ","
        << summarize(goa_ms).median << "," << summarize(exact_ms).median << ","
        << (at_budget > 0 ? "yes" : "no") << "\n";
  }
}

// Figure 12 (dynamic charging, Kaplanis, leaving at 06:00): on each map's ten paths of least
// Dijkstra distance, DG-CTA against Algorithm 1 and against always charging to full; per map, the
// heuristic against W-Dij; and the exact solver against each of them (the best of the ten paths
// for the fixed-path policies).
void figure_12(const Settings& settings, std::ostream& err) {
  struct Saved {
    std::vector<double> pct;
    std::size_t reaches = 0;  // the algorithm's plan is as fast as exact's
  };
  struct MapRows {
    bool routed = false;
    std::map<std::string, Saved> rows;  // "algorithm/baseline/unit"
  };
  std::ofstream csv(settings.out / "figure12.csv");
  csv << "places,mce,maps,no_route,algorithm,baseline,unit,count,mean_saved_pct,median_saved_pct,"
         "max_saved_pct,reaches_exact_share\n";
  auto per_map = [&](Instance instance) {
    MapRows out;
    instance.charging_model = "kaplanis";
    const Graph graph(instance);
    const auto charging = make_charging_model(instance);
    const Plan exact = solve_exact(graph, *charging);
    if (exact.status != Status::ok) return out;
    out.routed = true;
    auto add = [&](const std::string& key, Minutes mine, Minutes base) {
      Saved& saved = out.rows[key];
      saved.pct.push_back(100 * (base - mine) / base);
      saved.reaches += same_time(mine, exact.total_min);
    };
    Minutes best_cta = 1e300, best_dg = 1e300, best_full = 1e300;
    for (const auto& path : k_shortest_paths(graph, 10)) {
      const Plan full = full_charging_on_path(graph, *charging, path);
      const Plan cta = cta_on_path(graph, *charging, path);
      const Plan dg = dg_cta_on_path(graph, *charging, path);
      if (full.status != Status::ok || cta.status != Status::ok || dg.status != Status::ok)
        continue;
      add("dg-cta/cta/path", dg.total_min, cta.total_min);
      add("dg-cta/full/path", dg.total_min, full.total_min);
      best_cta = std::min(best_cta, cta.total_min);
      best_dg = std::min(best_dg, dg.total_min);
      best_full = std::min(best_full, full.total_min);
    }
    const Plan w_dij = solve_w_dij(graph, *charging);
    const Plan heuristic = solve_heuristic(graph, *charging);
    if (w_dij.status == Status::ok && heuristic.status != Status::no_route) {
      add("heuristic/w-dij/map", heuristic.total_min, w_dij.total_min);
      add("exact/w-dij/map", exact.total_min, w_dij.total_min);
      add("exact/heuristic/map", exact.total_min, heuristic.total_min);
    }
    if (best_dg < 1e300) {
      add("exact/dg-cta (best of 10 paths)/map", exact.total_min, best_dg);
      add("exact/cta (best of 10 paths)/map", exact.total_min, best_cta);
      add("exact/full (best of 10 paths)/map", exact.total_min, best_full);
    }
    return out;
  };
  auto per_point = [&](std::uint32_t places, double mce, const std::vector<MapRows>& results) {
    std::size_t no_route = 0;
    std::map<std::string, Saved> merged;
    for (const MapRows& result : results) {
      no_route += !result.routed;
      for (const auto& [key, saved] : result.rows) {
        Saved& into = merged[key];
        into.pct.insert(into.pct.end(), saved.pct.begin(), saved.pct.end());
        into.reaches += saved.reaches;
      }
    }
    for (const auto& [key, saved] : merged) {
      const std::size_t first = key.find('/'), last = key.rfind('/');
      const Summary summary = summarize(saved.pct);
      csv << places << "," << mce << "," << settings.maps << "," << no_route << ","
          << key.substr(0, first) << "," << key.substr(first + 1, last - first - 1) << ","
          << key.substr(last + 1) << "," << summary.count << "," << summary.mean << ","
          << summary.median << "," << summary.max << ","
          << static_cast<double>(saved.reaches) / static_cast<double>(summary.count) << "\n";
    }
  };
  for_each_point<MapRows>(settings, "figure 12", err, per_map, per_point);
}

// --- Plots: one PNG per figure, drawn by gnuplot from the CSV (the paper shows maxima) ---------

using Rows = std::vector<std::vector<std::string>>;

Rows read_csv(const std::filesystem::path& file) {
  Rows rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream split(line);
    for (std::string cell; std::getline(split, cell, ',');)
      cells.push_back(cell);
    if (!rows.empty() || !cells.empty()) rows.push_back(std::move(cells));
  }
  if (!rows.empty()) rows.erase(rows.begin());  // the header
  return rows;
}

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> points;
};

// One gnuplot panel: the series as inline data blocks, drawn as lines with points.
void panel(std::ostream& gp, const std::string& title, const std::vector<Series>& series) {
  static int block = 0;
  std::vector<std::string> names;
  for (const Series& one : series) {
    names.push_back("$d" + std::to_string(++block));
    gp << names.back() << " << EOD\n";
    for (const auto& [x, y] : one.points)
      gp << x << " " << y << "\n";
    gp << "EOD\n";
  }
  gp << "set title '" << title << "'\nplot ";
  for (std::size_t i = 0; i < series.size(); ++i)
    gp << (i ? ", " : "") << names[i] << " using 1:2 with linespoints title '" << series[i].title
       << "'";
  gp << "\n";
}

// The rows whose cells match `where` (column -> value), as (x, y) points.
Series select(const Rows& rows, std::string title, std::map<std::size_t, std::string> where,
              std::size_t x, std::size_t y) {
  Series series{std::move(title), {}};
  for (const auto& row : rows) {
    bool match = row.size() > std::max(x, y);
    for (const auto& [column, value] : where)
      match = match && row[column] == value;
    if (match) series.points.push_back({std::stod(row[x]), std::stod(row[y])});
  }
  return series;
}

// Runs gnuplot on `script` without a shell (paths come from the user); false if it cannot.
bool run_gnuplot(const std::filesystem::path& script) {
  const std::string path = script.string();
  std::vector<char> program{'g', 'n', 'u', 'p', 'l', 'o', 't', '\0'};
  std::vector<char> argument(path.begin(), path.end());
  argument.push_back('\0');
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ) != 0) return false;
  int status = 0;
  return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void plot(const Settings& settings, std::ostream& err) {
  const auto& out = settings.out;
  // One panel per number of places, 500 pixels each.
  const std::string columns = std::to_string(settings.sizes.size());
  const std::string width = std::to_string(500 * settings.sizes.size()) + ",450";
  std::vector<std::filesystem::path> scripts;
  auto start = [&](const std::string& name, const std::string& size, const std::string& header) {
    scripts.push_back(out / (name + ".gp"));
    auto gp = std::make_unique<std::ofstream>(scripts.back());
    *gp << "set terminal pngcairo size " << size << " font ',10'\nset output '"
        << (out / (name + ".png")).string() << "'\nset grid\nset key top right\n"
        << header;
    return gp;
  };
  // A figure of maxima against MCE, one panel per number of places.
  auto by_places =
      [&](const std::string& name, const std::string& title,
          const std::function<std::vector<Series>(const Rows&, const std::string&)>& series_for) {
        if (!std::filesystem::exists(out / (name + ".csv"))) return;
        const Rows rows = read_csv(out / (name + ".csv"));
        auto gp = start(name, width,
                        "set multiplot layout 1," + columns + " title '" + title +
                            "'\nset xlabel 'minimum charging efficiency'\n"
                            "set ylabel 'max. improvement (%)'\nset yrange [0:*]\n");
        for (std::uint32_t places : settings.sizes) {
          const std::string p = std::to_string(places);
          panel(*gp, p + " places", series_for(rows, p));
        }
        *gp << "unset multiplot\n";
      };
  by_places(
      "figure10", "Fig. 10: maximum time saved (Equation 28), static charging",
      [](const Rows& rows, const std::string& p) {
        std::vector<Series> series;
        for (const auto& [algorithm, baseline] : std::vector<std::pair<std::string, std::string>>{
                 {"goa", "d-dij"}, {"goa", "w-dij"}, {"exact", "d-dij"}, {"exact", "w-dij"}})
          series.push_back(select(rows, algorithm + " vs " + baseline,
                                  {{0, p}, {5, algorithm}, {6, baseline}}, 1, 9));
        return series;
      });
  if (std::filesystem::exists(out / "figure11.csv")) {
    const Rows rows = read_csv(out / "figure11.csv");
    auto gp = start("figure11", "700,450",
                    "set xlabel 'landing places'\nset ylabel 'ratio of running times'\n"
                    "set logscale y\n");
    panel(*gp, "Fig. 11: ER_pruning (>= where goa-unpruned hit its budget)",
          {select(rows, "goa-unpruned / goa (median)", {}, 0, 4),
           select(rows, "goa / exact (median)", {}, 0, 6)});
  }
  by_places(
      "figure12", "Fig. 12: maximum time saved, dynamic charging",
      [](const Rows& rows, const std::string& p) {
        return std::vector<Series>{
            select(rows, "DG-CTA vs CTA", {{0, p}, {4, "dg-cta"}, {5, "cta"}}, 1, 10),
            select(rows, "DG-CTA vs always full", {{0, p}, {4, "dg-cta"}, {5, "full"}}, 1, 10),
            select(rows, "heuristic vs W-Dij", {{0, p}, {4, "heuristic"}, {5, "w-dij"}}, 1, 10),
            select(rows, "exact vs W-Dij", {{0, p}, {4, "exact"}, {5, "w-dij"}}, 1, 10)};
      });
  for (const auto& script : scripts) {
    std::filesystem::path png = script;
    png.replace_extension(".png");
    if (!run_gnuplot(script))
      err << "gnuplot could not draw " << png.string() << " (is gnuplot installed?); "
          << script.string() << " is ready for it\n";
  }
}

}  // namespace

int experiment_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "sunroute experiment: the paper's Section 8 experiments (docs/RESULTS.md)");
  options.add_options()("help,h", "show this help")(
      "figure", po::value<std::string>()->default_value("all"), "10, 11, 12 or all")(
      "maps", po::value<std::uint32_t>()->default_value(200), "random maps per point")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the experiment")(
      "out", po::value<std::string>()->default_value("results"), "folder for the CSV files")(
      "threads",
      po::value<unsigned>()->default_value(std::max(1u, std::thread::hardware_concurrency())),
      "threads for figure 10 (figure 11 times one map at a time)")(
      "quick", "a small run: 20 maps, 40 places, MCE 0.1, 0.5 and 0.9");
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    const std::string figure = values["figure"].as<std::string>();
    if (figure != "10" && figure != "11" && figure != "12" && figure != "all")
      fail(ErrorCode::invalid_argument, "--figure must be 10, 11, 12 or all", "--figure");
    const bool quick = values.count("quick") > 0;
    Settings settings{
        quick ? 20u : values["maps"].as<std::uint32_t>(),
        values["seed"].as<std::uint64_t>(),
        quick ? std::vector<std::uint32_t>{40} : std::vector<std::uint32_t>{40, 60, 80},
        quick ? std::vector<double>{0.1, 0.5, 0.9}
              : std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9},
        values["out"].as<std::string>(),
        values["threads"].as<unsigned>()};
    if (settings.maps == 0) fail(ErrorCode::invalid_argument, "--maps must be >= 1", "--maps");
    std::error_code error;
    std::filesystem::create_directories(settings.out, error);
    if (error)
      fail(ErrorCode::io_error, "cannot create " + settings.out.string() + ": " + error.message(),
           "--out");
    if (figure == "10" || figure == "all") figure_10(settings, err);
    if (figure == "11" || figure == "all") figure_11(settings, err);
    if (figure == "12" || figure == "all") figure_12(settings, err);
    plot(settings, err);
    out << "wrote " << (settings.out / "figure*.csv").string() << " and .png\n";
    return 0;
  });
}

}  // namespace sunroute::cli
