// The load generator of `sunroute load` against a real server whose handler answers 200, 503 and
// 404 in turn and holds one request past the client's time-out: every answer the client counts
// was given by the server, in its class, and the held one is a time-out, not an answer.
#include "server/http/load_client.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <memory>
#include <thread>

using namespace sunroute::http;
using namespace sunroute::test;

TEST_CASE("the load client ties each answer to its status and counts time-outs apart") {
  struct Counts {
    std::atomic<int> calls{0}, returned{0};
    std::array<std::atomic<int>, 3> by_class{};  // 200, 503, 404
  };
  auto counts = std::make_shared<Counts>();
  constexpr int kHeld =
      8;  // the 9th request (a 404: 8 % 3 == 2) is held 600 ms, past the 200 ms time-out
  Handler handler = [counts](const Request& request) {
    const int n = counts->calls++;
    if (n == kHeld) std::this_thread::sleep_for(600ms);
    const int kind = n % 3;
    ++counts->by_class[kind];
    ++counts->returned;
    const unsigned status = kind == 0 ? 200 : kind == 1 ? 503 : 404;
    return text_response(status, "n" + std::to_string(n), request.version());
  };
  Config config = test_config();
  config.worker_threads = 4;
  RunningServer server(config, handler);

  LoadSpec spec;
  spec.port = server.port();
  spec.method = "POST";
  spec.target = "/anything";
  spec.body = R"({"x":1})";
  spec.connections = 3;
  spec.duration = 1000ms;
  spec.timeout = 200ms;
  const LoadResult result = run_load(spec);
  // The held call (and any in flight at the end) may still be running on a busy machine.
  const auto patience = std::chrono::steady_clock::now() + kPatience;
  while (counts->returned < counts->calls && std::chrono::steady_clock::now() < patience)
    std::this_thread::sleep_for(10ms);
  REQUIRE(counts->returned == counts->calls);

  CHECK(result.seconds == Approx(1.0));
  CHECK(result.timeouts == 1);
  CHECK(result.connection_errors == 0);
  const std::size_t accepted = result.accepted_ms.size(), refused = result.refused_ms.size();
  CHECK(accepted > 10);
  CHECK(refused > 10);
  CHECK(result.other_status > 10);
  // The client never counts more of a class than the server gave; it misses at most the answers
  // in flight at the end (one a connection) and the held one (a 404, counted as a time-out).
  CHECK(accepted <= static_cast<std::size_t>(counts->by_class[0].load()));
  CHECK(refused <= static_cast<std::size_t>(counts->by_class[1].load()));
  CHECK(result.other_status + 1 <= static_cast<std::size_t>(counts->by_class[2].load()));
  const std::size_t seen = accepted + refused + result.other_status + result.timeouts;
  CHECK(seen + spec.connections >= static_cast<std::size_t>(counts->calls.load()));
  CHECK(seen <= static_cast<std::size_t>(counts->calls.load()));
  // Latencies are sorted, positive and within the time-out.
  REQUIRE(!result.accepted_ms.empty());
  CHECK(std::is_sorted(result.accepted_ms.begin(), result.accepted_ms.end()));
  CHECK(result.accepted_ms.front() > 0);
  CHECK(result.accepted_ms.back() < 200);
  CHECK(LoadResult::percentile(result.accepted_ms, 100) == result.accepted_ms.back());
  CHECK(LoadResult::percentile(result.accepted_ms, 0) == result.accepted_ms.front());
  CHECK(result.accepted_per_second() == Approx(static_cast<double>(accepted)));
}

TEST_CASE("percentiles are nearest-rank") {
  const std::vector<double> values{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  CHECK(LoadResult::percentile(values, 50) == 5);
  CHECK(LoadResult::percentile(values, 99) == 10);
  CHECK(LoadResult::percentile(values, 10) == 1);
  CHECK(LoadResult::percentile(values, 11) == 2);
  CHECK(LoadResult::percentile({}, 99) == 0);
}

TEST_CASE("nothing listening is connection errors, not answers") {
  // A port just released by a server: nothing listens there now.
  std::uint16_t port = 0;
  {
    RunningServer server(test_config(), echo);
    port = server.port();
  }
  LoadSpec spec;
  spec.port = port;
  spec.duration = 200ms;
  const LoadResult result = run_load(spec);
  CHECK(result.accepted_ms.empty());
  CHECK(result.timeouts == 0);
  CHECK(result.connection_errors > 0);
  CHECK(result.connection_errors < 100);  // it pauses between tries instead of spinning
}
