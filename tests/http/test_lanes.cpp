// The two lanes of workers: a quick-lane request is answered while every work-lane worker is
// held; a work-lane request that cannot start within the queue timeout, or finds the queue
// full, is answered 503 Busy with Retry-After at once and never runs; and the WorkQueue itself.
#include "server/http/server.hpp"
#include "server/http/work_queue.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <string>
#include <thread>

using namespace sunroute::http;
using namespace sunroute::test;
using sunroute::http::detail::WorkQueue;
namespace bhttp = boost::beast::http;

namespace {

// Targets under /work go to the work lane, everything else to the quick lane.
Hooks lanes_by_target() {
  Hooks hooks;
  hooks.lane = [](const bhttp::request_header<>& header) {
    return header.target().starts_with("/work") ? Lane::work : Lane::quick;
  };
  return hooks;
}

// A handler that holds /work/slow at `gate` and counts every call.
Handler holding(std::shared_ptr<Gate> gate, std::shared_ptr<std::atomic<int>> calls) {
  return [gate, calls](const Request& request) {
    ++*calls;
    if (request.target() == "/work/slow") gate->pass();
    return echo(request);
  };
}

}  // namespace

TEST_CASE("a quick-lane request is answered while every work-lane worker is held") {
  auto gate = std::make_shared<Gate>();
  auto calls = std::make_shared<std::atomic<int>>(0);
  Config config = test_config();
  config.worker_threads = 1;
  config.quick_threads = 1;
  config.queue_timeout = 5s;
  RunningServer server(config, holding(gate, calls), lanes_by_target());
  Client slow(server.port());
  slow.send(request_text("GET", "/work/slow"));
  REQUIRE(gate->wait_for_arrivals());

  // The only work-lane worker is held; /health is on the other lane.
  Client health(server.port());
  health.send(request_text("GET", "/health"));
  CHECK(health.read_response().body() == "GET /health ");

  gate->open();
  CHECK(slow.read_response().body() == "GET /work/slow ");
}

TEST_CASE("a work-lane request that cannot start within the queue timeout is answered 503") {
  auto gate = std::make_shared<Gate>();
  auto calls = std::make_shared<std::atomic<int>>(0);
  Config config = test_config();
  config.worker_threads = 1;
  config.queue_timeout = 300ms;
  RunningServer server(config, holding(gate, calls), lanes_by_target());
  Client slow(server.port());
  slow.send(request_text("GET", "/work/slow"));
  REQUIRE(gate->wait_for_arrivals());

  Client waiting(server.port());
  const auto sent = std::chrono::steady_clock::now();
  waiting.send(request_text("POST", "/work/route", "Content-Type: text/plain\r\n", "x"));
  const Response busy = waiting.read_response();
  const auto waited = std::chrono::steady_clock::now() - sent;
  CHECK(busy.result_int() == 503);
  CHECK(busy[bhttp::field::retry_after] == "1");  // 300 ms, rounded up to whole seconds
  CHECK(to_string(busy.body()).find("queue timeout of 300 ms") != std::string::npos);
  CHECK(busy.keep_alive());
  // Answered when the timeout passed, not when the held worker came free.
  CHECK(waited >= 300ms);
  CHECK(*calls == 1);  // the refused request never ran

  gate->open();
  CHECK(slow.read_response().body() == "GET /work/slow ");
  // The refused client may try again on the same connection, and now it runs.
  waiting.send(request_text("POST", "/work/route", "Content-Type: text/plain\r\n", "x"));
  CHECK(waiting.read_response().body() == "POST /work/route x");
  CHECK(*calls == 2);
}

TEST_CASE("a work-lane request that finds queue_limit waiting is answered 503 at once") {
  auto gate = std::make_shared<Gate>();
  auto calls = std::make_shared<std::atomic<int>>(0);
  Config config = test_config();
  config.worker_threads = 1;
  config.queue_limit = 1;
  config.queue_timeout = 5s;
  RunningServer server(config, holding(gate, calls), lanes_by_target());
  Client slow(server.port());
  slow.send(request_text("GET", "/work/slow"));
  REQUIRE(gate->wait_for_arrivals());
  Client queued(server.port());
  queued.send(request_text("GET", "/work/queued"));
  // The first waits; the second finds the queue full. (The quick lane has no such bound.)
  Client refused(server.port());
  std::this_thread::sleep_for(50ms);  // let the server queue the first
  refused.send(request_text("GET", "/work/refused"));
  const Response busy = refused.read_response();
  CHECK(busy.result_int() == 503);
  CHECK(to_string(busy.body()).find("1 requests are waiting already") != std::string::npos);
  Client health(server.port());
  health.send(request_text("GET", "/health"));
  CHECK(health.read_response().result_int() == 200);

  gate->open();
  CHECK(slow.read_response().body() == "GET /work/slow ");
  CHECK(queued.read_response().body() == "GET /work/queued ");
  CHECK(*calls == 3);  // slow, queued, health: never the refused one
}

TEST_CASE("a WorkQueue runs jobs in order, and a withdrawn job never runs") {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> first_started;
  auto ran = std::make_shared<std::atomic<int>>(0);
  auto destroyed = std::make_shared<std::atomic<int>>(0);
  struct Witness {  // counts the destruction of the job that owns it
    std::shared_ptr<std::atomic<int>> count;
    ~Witness() {
      if (count) ++*count;
    }
  };
  {
    WorkQueue queue(1, 2);
    REQUIRE(queue.submit([&, released] {
      first_started.set_value();
      released.wait();
      ++*ran;
    }));
    first_started.get_future().wait();
    auto witness = std::make_shared<Witness>();
    witness->count = destroyed;
    const auto second = queue.submit([ran, witness = std::move(witness)] { ++*ran; });
    const auto third = queue.submit([ran] { *ran += 10; });
    REQUIRE(second);
    REQUIRE(third);
    CHECK_FALSE(queue.submit([] {}));  // two wait already
    CHECK(queue.waiting() == 2);
    CHECK(queue.withdraw(*second));
    CHECK(*destroyed == 1);  // destroyed, unrun, before withdraw returned
    CHECK_FALSE(queue.withdraw(*second));
    CHECK(queue.waiting() == 1);
    release.set_value();
    while (*ran < 11)
      std::this_thread::sleep_for(1ms);
    CHECK_FALSE(queue.withdraw(*third));  // it ran
    CHECK(*ran == 11);
  }
  CHECK(*ran == 11);
}

TEST_CASE("a WorkQueue being destroyed finishes the running job and drops the waiting ones") {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> started;
  std::atomic<int> ran{0};
  std::thread releaser;
  {
    WorkQueue queue(1, 0);
    queue.submit([&, released] {
      started.set_value();
      released.wait();
      ++ran;
    });
    started.get_future().wait();
    queue.submit([&] { ran += 10; });
    // The destructor has taken the waiting job away before the running one can finish.
    releaser = std::thread([&] {
      std::this_thread::sleep_for(100ms);
      release.set_value();
    });
  }
  releaser.join();
  CHECK(ran == 1);
}
