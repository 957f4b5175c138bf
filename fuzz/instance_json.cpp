// Fuzz target instance_json: what `sunroute solve` and POST /api/v1/solve read. The bytes go
// through the same functions as solve's (io::parse_json, io::read_solve_request); an instance
// that reads must write back (io::write_instance) to JSON that reads again to the same instance;
// small ones are then solved under a tiny budget and their plan written (io::run_solve).
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/solve.hpp"

namespace {

using namespace sunroute;

constexpr const char* kTarget = "instance_json";

void one_input(std::string_view text) {
  io::SolveRequest request = io::read_solve_request(io::parse_json(text));

  // The documented round trip: write_instance's JSON reads back to the same request.
  const std::string written = io::write_instance(request).dump();
  std::string again;
  try {
    again = io::write_instance(io::read_solve_request(io::parse_json(written))).dump();
  } catch (const Error& error) {
    fuzz::check(false, kTarget,
                "write_instance wrote what read_solve_request refuses: " +
                    std::string(error.what()) + " at " + error.pointer() + " in " + written);
  }
  fuzz::check(again == written, kTarget,
              "write_instance does not read back the same: " + written + " then " + again);

  // Solve only what stays fast per input: a few places, the server's bound on the time step,
  // a budget of milliseconds instead of a minute.
  if (request.instance.places.size() > 12 || request.instance.time_step_min < 0.05) return;
  Instance& instance = request.instance;
  instance.budget.time_limit_ms = std::min(instance.budget.time_limit_ms, 5.0);
  instance.budget.max_expansions = std::min<std::uint64_t>(instance.budget.max_expansions, 20'000);
  instance.heuristic.max_paths = std::min<std::uint64_t>(instance.heuristic.max_paths, 2'000);
  instance.heuristic.nop_max = std::min<std::uint32_t>(instance.heuristic.nop_max, 4);
  (void)io::run_solve(request).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(kTarget, [&] { one_input(fuzz::as_text(data, size)); });
  return 0;
}
