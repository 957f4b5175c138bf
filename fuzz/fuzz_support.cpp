#include "fuzz/fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "core/error.hpp"

namespace sunroute::fuzz {
namespace {

[[noreturn]] void finding(const char* target, const std::string& kind, const std::string& what) {
  std::fprintf(stderr, "\n==sunroute-fuzz== %s: %s: %s\n", target, kind.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();  // libFuzzer's deadly-signal handler prints the stack and saves the input
}

// Removes the scratch directory when the process ends normally (libFuzzer's -max_total_time,
// the replay driver).
struct Scratch {
  std::string path;
  ~Scratch() {
    std::error_code ignored;
    if (!path.empty()) std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

void run_input(const char* target, const std::function<void()>& body) {
  try {
    body();
  } catch (const Error& error) {
    const ErrorInfo& row = error.info();
    // SUNROUTE_FUZZ_VERBOSE=1: each refusal, to see what a seed or an input reaches.
    static const bool verbose = std::getenv("SUNROUTE_FUZZ_VERBOSE") != nullptr;
    if (verbose)
      std::fprintf(stderr, "%s: %s: %s [%s]\n", target, std::string(row.name).c_str(), error.what(),
                   error.pointer().c_str());
    if (row.http_status >= 500 || row.exit_status == 1)
      finding(target, "Error " + std::string(row.name) + " (a 5xx)",
              std::string(error.what()) + " [pointer " + error.pointer() + "]");
  } catch (const std::exception& error) {
    finding(target, std::string("unexpected exception ") + typeid(error).name(), error.what());
  } catch (...) {
    finding(target, "unexpected exception", "not a std::exception");
  }
}

void check(bool condition, const char* target, const std::string& what) {
  if (!condition) finding(target, "property violated", what);
}

const geo::GeoMap& small_map() {
  static const geo::GeoMap map = [] {
    geo::GeoMap built;
    built.name = "fuzz";
    built.time_zone = "America/Phoenix";
    constexpr double lon0 = -112.0740;
    constexpr double lat0 = 33.4484;
    // About 0.93 km per 0.01 degree of longitude here, 1.11 km per 0.01 of latitude: neighbours
    // are within the 1.5 km range, the far places need a charging stop or two.
    built.stores.push_back({"S01", "Downtown", {lon0, lat0}, 2, 1.0});
    built.stores.push_back({"S02", "Encanto", {lon0 - 0.03, lat0 + 0.02}, 1, 0.8});
    const char* ids[] = {"P0001", "P0002", "P0003", "P0004", "P0005", "P0006", "P0007",
                         "P0008", "P0009", "P0010", "P0250", "P0251", "P0334", "P0400"};
    for (int i = 0; i < 14; ++i) {
      geo::LandingPlace place;
      place.id = ids[i];
      place.name = std::string("place ") + ids[i];
      place.position = {lon0 + 0.008 * (i % 5) - 0.012, lat0 + 0.007 * (i / 5) - 0.004};
      place.rho = 0.2 + 0.06 * i;
      place.capacity = 1 + i % 3;
      place.store_id = i % 2 == 0 ? "S01" : "S02";
      built.places.push_back(place);
    }
    // P0251 closed on 2025-03-20 from 08:00 to 10:00 local time (UTC-7).
    built.places[11].closed.push_back({1742482800, 1742490000});
    return built;
  }();
  return map;
}

const std::string& scratch_dir() {
  static const Scratch scratch = [] {
    std::error_code error;
    std::filesystem::path base = std::filesystem::exists("/dev/shm", error)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    if (const char* tmp = std::getenv("TMPDIR"); tmp && *tmp) base = tmp;
    const std::filesystem::path path = base / ("sunroute-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return Scratch{path.string()};
  }();
  return scratch.path;
}

std::string write_scratch(const std::string& name, std::string_view bytes) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace sunroute::fuzz

#ifdef SUNROUTE_FUZZ_SUPPRESSIONS
// UBSan's options when UBSAN_OPTIONS does not say otherwise: halt on the first report (also a
// recoverable float-cast-overflow), with its stack, except the open findings listed in
// fuzz/ubsan.supp. The same however a target is run (./dev fuzz, by hand, a replay).
extern "C" const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1:suppressions=" SUNROUTE_FUZZ_SUPPRESSIONS;
}
#endif
