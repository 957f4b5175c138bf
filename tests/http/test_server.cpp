// Requests that are answered: round trips, persistent connections, pipelining, HEAD, chunked
// bodies, 100-continue, concurrency between connections, a handler that throws, the hooks.
#include "server/http/server.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace sunroute::http;
using namespace sunroute::test;
namespace bhttp = boost::beast::http;

TEST_CASE("a GET and a POST on one persistent connection, then Connection: close") {
  RunningServer server(test_config(), echo);
  Client client(server.port());

  client.send(request_text("GET", "/hello"));
  const Response first = client.read_response();
  CHECK(first.result_int() == 200);
  CHECK(first.body() == "GET /hello ");
  CHECK(first.keep_alive());

  client.send(request_text("POST", "/echo", "Content-Type: text/plain\r\n", "payload"));
  const Response second = client.read_response();
  CHECK(second.body() == "POST /echo payload");
  CHECK(second[bhttp::field::content_length] == "18");
  CHECK(second.keep_alive());

  client.send(request_text("GET", "/last", "Connection: close\r\n"));
  const Response last = client.read_response();
  CHECK(last.result_int() == 200);
  CHECK_FALSE(last.keep_alive());
  const Closing closing = client.wait_for_close();
  CHECK(closing.closed);
  CHECK(closing.received.empty());
}

TEST_CASE("HTTP/1.0 is closed after the answer unless the client asks to keep it") {
  RunningServer server(test_config(), echo);
  SECTION("by default") {
    Client client(server.port());
    client.send(request_text("GET", "/", "", "", "HTTP/1.0"));
    const Response response = client.read_response();
    CHECK(response.version() == 10);
    CHECK_FALSE(response.keep_alive());
    CHECK(client.wait_for_close().closed);
  }
  SECTION("with Connection: keep-alive") {
    Client client(server.port());
    client.send(request_text("GET", "/one", "Connection: keep-alive\r\n", "", "HTTP/1.0"));
    CHECK(client.read_response().keep_alive());
    client.send(request_text("GET", "/two", "Connection: keep-alive\r\n", "", "HTTP/1.0"));
    CHECK(client.read_response().body() == "GET /two ");
  }
}

TEST_CASE("pipelined requests are answered in order") {
  RunningServer server(test_config(), echo);
  Client client(server.port());
  client.send(request_text("GET", "/a") + request_text("POST", "/b", "", "bee") +
              request_text("GET", "/c"));
  CHECK(client.read_response().body() == "GET /a ");
  CHECK(client.read_response().body() == "POST /b bee");
  CHECK(client.read_response().body() == "GET /c ");
}

TEST_CASE("a chunked request body is read whole") {
  RunningServer server(test_config(), echo);
  Client client(server.port());
  client.send(
      "POST /chunks HTTP/1.1\r\nHost: test\r\nTransfer-Encoding: chunked\r\n\r\n"
      "5\r\nhello\r\n6\r\n world\r\n0\r\n\r\n");
  CHECK(client.read_response().body() == "POST /chunks hello world");
}

TEST_CASE("a HEAD answer is a header only, with the length GET would have") {
  RunningServer server(test_config(), [](const Request&) { return text_response(200, "hello"); });
  Client client(server.port());
  client.send(request_text("HEAD", "/"));
  const Response head = client.read_response(true);
  CHECK(head[bhttp::field::content_length] == "5");
  // Had the body been sent, it would be read here as the start of the next answer.
  client.send(request_text("GET", "/"));
  CHECK(client.read_response().body() == "hello");
}

TEST_CASE("Expect: 100-continue is answered before the body is read") {
  RunningServer server(test_config(), echo);
  Client client(server.port());
  client.send(
      "POST /upload HTTP/1.1\r\nHost: test\r\nContent-Length: 5\r\nExpect: 100-continue\r\n\r\n");
  CHECK(client.read_response().result_int() == 100);
  client.send("hello");
  CHECK(client.read_response().body() == "POST /upload hello");
}

TEST_CASE("a slow handler does not hold up another connection") {
  auto gate = std::make_shared<Gate>();
  RunningServer server(test_config(), [gate](const Request& request) {
    if (request.target() == "/slow") gate->pass();
    return echo(request);
  });
  Client slow(server.port());
  slow.send(request_text("GET", "/slow"));
  REQUIRE(gate->wait_for_arrivals());

  // Answered while the slow handler is held at the gate.
  Client fast(server.port());
  fast.send(request_text("GET", "/fast"));
  CHECK(fast.read_response().body() == "GET /fast ");

  gate->open();
  CHECK(slow.read_response().body() == "GET /slow ");
}

TEST_CASE("a handler that throws is answered 500 and the server keeps serving") {
  Recorder log;
  Hooks hooks;
  hooks.error_log = [&log](std::string_view message) { log.add(std::string(message)); };
  RunningServer server(
      test_config(),
      [](const Request& request) -> Response {
        if (request.target() == "/throw") throw std::runtime_error("routing exploded");
        return echo(request);
      },
      hooks);
  Client client(server.port());
  client.send(request_text("GET", "/throw"));
  const Response failed = client.read_response();
  CHECK(failed.result_int() == 500);
  CHECK(failed.body().find("exploded") == std::string::npos);  // not told to the client
  CHECK(failed.keep_alive());  // the request was read whole: the connection is still in step

  client.send(request_text("GET", "/after"));
  CHECK(client.read_response().body() == "GET /after ");

  const auto lines = log.wait_for(1);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] == "the handler failed on /throw: routing exploded");
}

TEST_CASE("the transport's own answers come from the error responder") {
  Hooks hooks;
  hooks.error_responder = [](sunroute::ErrorCode code, std::string_view detail, unsigned version,
                             bool keep_alive) {
    const unsigned status = sunroute::error_info(code).http_status;
    Response response{static_cast<bhttp::status>(status), version};
    response.set(bhttp::field::content_type, "application/problem+json");
    response.body() =
        "{\"status\":" + std::to_string(status) + ",\"detail\":\"" + std::string(detail) + "\"}";
    response.keep_alive(keep_alive);
    return response;
  };
  RunningServer server(
      test_config(),
      [](const Request& request) -> Response {
        if (request.target() == "/throw") throw std::logic_error("bug");
        return echo(request);
      },
      hooks);

  Client big(server.port());
  big.send(request_text("GET", "/", "X-Big: " + std::string(16 * 1024, 'a') + "\r\n"));
  const Response too_big = big.read_response();
  CHECK(too_big.result_int() == 431);
  CHECK(too_big[bhttp::field::content_type] == "application/problem+json");
  CHECK(too_big.body() == R"({"status":431,"detail":"the request header exceeds 8192 bytes"})");
  CHECK_FALSE(too_big.keep_alive());  // the transport decides, whatever the responder said

  Client thrower(server.port());
  thrower.send(request_text("GET", "/throw"));
  const Response failed = thrower.read_response();
  CHECK(failed.result_int() == 500);
  CHECK(failed.body() == R"({"status":500,"detail":"internal error"})");
}

TEST_CASE("the observer sees every answer, the transport's own included") {
  Recorder seen;
  Hooks hooks;
  hooks.observer = [&seen](const Request& request, const Response& response,
                           std::chrono::microseconds duration) {
    seen.add(to_string(request.method_string()) + " " + to_string(request.target()) + " " +
             std::to_string(response.result_int()) + (duration.count() >= 0 ? "" : " negative"));
  };
  RunningServer server(test_config(), echo, hooks);
  Client client(server.port());
  client.send(request_text("POST", "/solve", "", "{}"));
  CHECK(client.read_response().result_int() == 200);
  Client bad(server.port());
  bad.send("POST / HTTP/1.1\r\nHost: test\r\nTransfer-Encoding: gzip\r\n\r\n");
  CHECK(bad.read_response().result_int() == 400);

  auto lines = seen.wait_for(2);
  std::sort(lines.begin(), lines.end());
  CHECK(lines == std::vector<std::string>{"POST / 400", "POST /solve 200"});
}

TEST_CASE("many clients at once, on two I/O threads, are all answered") {
  Config config = test_config();
  config.io_threads = 2;
  RunningServer server(config, echo);
  constexpr int kClients = 16;
  constexpr int kRequests = 5;
  std::vector<std::thread> clients;
  std::atomic<int> answered{0};
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&server, &answered, c] {
      try {
        Client client(server.port());
        for (int r = 0; r < kRequests; ++r) {
          const std::string body = std::to_string(c) + "." + std::to_string(r);
          client.send(request_text("POST", "/n", "", body));
          if (client.read_response().body() == "POST /n " + body) ++answered;
        }
      } catch (const std::exception&) {
        // Counted as unanswered; an exception must not leave the thread.
      }
    });
  }
  for (std::thread& client : clients)
    client.join();
  CHECK(answered == kClients * kRequests);
}
