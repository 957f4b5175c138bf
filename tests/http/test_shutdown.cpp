// Graceful shutdown: stop() and signals, requests in flight, idle connections, the drain bound.
#include "server/http/server.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <csignal>
#include <future>
#include <memory>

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

TEST_CASE("after the drain time connections close, but run() still waits for the handler") {
  Config config = test_config();
  config.drain_timeout = 100ms;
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
