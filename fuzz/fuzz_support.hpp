#pragma once
// What the fuzz targets share (docs/RELIABILITY.md): the rule for what is a finding, the small
// fixed map the route and mission bodies are read against, and a private directory for the GIS
// files an import target writes.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "geo/geo_map.hpp"

namespace sunroute::fuzz {

// The input as text (JSON readers take a string_view; the bytes stay as they are).
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs one input. An Error of the table (core/error.hpp) whose row is the caller's mistake
// (a 4xx, exit status 2 or 3) is the documented answer to a bad input and ends the input
// normally. Anything else reaching the edge is a finding and aborts, so that libFuzzer (or the
// replay driver) reports it with the input: an Error whose row is 5xx (`internal` and the
// like: a bug by the table's own words), any other exception (std::invalid_argument from a
// broken precondition, nlohmann's type_error, std::length_error: the API would answer 500 and
// the command line exit 1), and of course a sanitizer report or a crash.
void run_input(const char* target, const std::function<void()>& body);

// Aborts with `what` when `condition` is false: a property a target checks (a round trip).
void check(bool condition, const char* target, const std::string& what);

// A small map on real coordinates in downtown Phoenix (America/Phoenix): stores S01 and S02,
// landing places P0001..P0010, P0250, P0251, P0334 and P0400 (the ids the tests' bodies name),
// with a closure on P0251, capacities, and no regions. Built once.
const geo::GeoMap& small_map();

// A directory of this process's own for files an import target writes (under TMPDIR, /dev/shm
// when it exists: no disk I/O per input). Created once, removed at exit.
const std::string& scratch_dir();

// Writes `bytes` to scratch_dir()/name and returns the path.
std::string write_scratch(const std::string& name, std::string_view bytes);

}  // namespace sunroute::fuzz
