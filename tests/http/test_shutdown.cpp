// Graceful shutdown: stop() and signals, requests in flight, idle connections, the drain bound.
#include "server/http/server.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <future>
#include <memory>
#include <thread>

using namespace sunroute::http;
using namespace sunroute::test;

namespace {

Handler held_at(const std::shared_ptr<Gate>& gate) {
  return [gate](const Request& request) {
    if (request.target() == "/slow") gate->pass();
    return echo(request);
  };
}

}  // namespace

TEST_CASE("stop() lets a request in flight finish, closes idle connections, and run() returns") {
  auto gate = std::make_shared<Gate>();
  RunningServer server(test_config(), held_at(gate));
  Client idle(server.port());
  idle.send(request_text("GET", "/"));
  REQUIRE(idle.read_response().keep_alive());
  Client busy(server.port());
  busy.send(request_text("GET", "/slow"));
  REQUIRE(gate->wait_for_arrivals());

  server.stop();
  const Closing closing = idle.wait_for_close();
  CHECK(closing.closed);
  CHECK(closing.received.empty());
  // The listener closed before the idle connections did.
  CHECK_THROWS(Client(server.port()));
  CHECK_FALSE(server.wait_until_stopped(0ms));  // the handler still runs

  gate->open();
  const Response response = busy.read_response();
  CHECK(response.body() == "GET /slow ");
  CHECK_FALSE(response.keep_alive());
  CHECK(server.wait_until_stopped());
}

TEST_CASE("after the drain time connections close, and a handler has the cancel grace to return") {
  Config config = test_config();
  config.drain_timeout = 100ms;
  config.cancel_grace = 10s;
  auto gate = std::make_shared<Gate>();
  RunningServer server(config, held_at(gate));
  Client busy(server.port());
  busy.send(request_text("GET", "/slow"));
  REQUIRE(gate->wait_for_arrivals());

  server.stop();
  const Closing closing = busy.wait_for_close();
  CHECK(closing.closed);
  CHECK(closing.received.empty());
  CHECK_FALSE(server.wait_until_stopped(0ms));  // a handler cannot be interrupted

  gate->open();
  CHECK(server.wait_until_stopped());
  CHECK(server.abandoned() == 0);
}

TEST_CASE("the drain time over, the cancel hook asks handlers to return, and they answer nobody") {
  Config config = test_config();
  config.drain_timeout = 200ms;
  config.cancel_grace = 10s;
  auto cancelled = std::make_shared<std::atomic<bool>>(false);
  auto gate = std::make_shared<Gate>();
  gate->open();  // it only says when the handler has begun
  Hooks hooks;
  hooks.cancel = [cancelled] { cancelled->store(true); };
  // A long handler that gives up when cancelled (as an import does).
  RunningServer server(
      config,
      [cancelled, gate](const Request& request) {
        if (request.target() == "/long") {
          gate->pass();
          while (!cancelled->load())
            std::this_thread::sleep_for(5ms);
        }
        return echo(request);
      },
      hooks);
  Client busy(server.port());
  busy.send(request_text("GET", "/long"));
  REQUIRE(gate->wait_for_arrivals());
  const auto stopping = std::chrono::steady_clock::now();
  server.stop();
  CHECK(server.wait_until_stopped(5s));
  CHECK(std::chrono::steady_clock::now() - stopping < 3s);  // not the grace: the handler returned
  CHECK(cancelled->load());
  CHECK(server.abandoned() == 0);
  CHECK(busy.wait_for_close().closed);
}

TEST_CASE("a handler that never returns is abandoned after the drain time and the grace") {
  Config config = test_config();
  config.drain_timeout = 200ms;
  config.cancel_grace = 300ms;
  auto gate = std::make_shared<Gate>();
  auto log = std::make_shared<Recorder>();
  Hooks hooks;
  hooks.error_log = [log](std::string_view line) { log->add(std::string(line)); };
  {
    RunningServer server(config, held_at(gate), hooks);
    Client busy(server.port());
    busy.send(request_text("GET", "/slow"));
    REQUIRE(gate->wait_for_arrivals());
    const auto stopping = std::chrono::steady_clock::now();
    server.stop();
    // run() returns although the handler still runs: shutdown always ends.
    CHECK(server.wait_until_stopped(5s));
    CHECK(std::chrono::steady_clock::now() - stopping < 3s);
    CHECK(server.abandoned() == 1);
    bool said = false;
    for (const std::string& line : log->lines())
      said = said || line.find("1 handler call was still running") != std::string::npos;
    CHECK(said);
  }              // the server's destructor does not wait for it either
  gate->open();  // lets the abandoned handler end; its answer goes nowhere
}

TEST_CASE("stop() before run(): run() returns at once") {
  Config config = test_config();
  Server server(config, echo);
  server.stop();
  server.stop();  // twice is harmless
  auto running = std::async(std::launch::async, [&server] { server.run(); });
  CHECK(running.wait_for(kPatience) == std::future_status::ready);
}

TEST_CASE("SIGTERM stops a server that handles signals") {
  Config config = test_config();
  config.handle_signals = true;
  RunningServer server(config, echo);
  // Once a request is answered, run() has installed the signal handler (it does so before it
  // starts accepting), so the signal cannot end the test process instead.
  Client client(server.port());
  client.send(request_text("GET", "/"));
  REQUIRE(client.read_response().result_int() == 200);

  std::raise(SIGTERM);
  CHECK(client.wait_for_close().closed);
  CHECK(server.wait_until_stopped());
}
