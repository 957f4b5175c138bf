// Requests the transport refuses by itself, and the deadlines and limits that protect it: body
// and header size, framing, slow clients, idle connections, connection count, accept errors.
#include "server/http/server.hpp"
#include "tests/http/test_client.hpp"

#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

using namespace sunroute::http;
using namespace sunroute::test;
namespace bhttp = boost::beast::http;

namespace {

// 64 KiB for uploads, 1 KiB for everything else (the real API: 64 MiB and 1 MiB).
std::uint64_t test_body_limit(const bhttp::request_header<>& header) {
  return header.target().starts_with("/upload") ? 64 * 1024 : 1024;
}

std::string chunked(const std::string& body) {
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", body.size());
  return size + body + "\r\n";
}

}  // namespace

TEST_CASE("a body over the endpoint's limit is answered 413 before it is read") {
  Hooks hooks;
  hooks.body_limit = test_body_limit;
  RunningServer server(test_config(), echo, hooks);
  Client client(server.port());

  SECTION("a declared 100 MiB, of which nothing is sent") {
    client.send("POST /json HTTP/1.1\r\nHost: test\r\nContent-Length: 104857600\r\n\r\n");
    const Response response = client.read_response();
    CHECK(response.result_int() == 413);
    CHECK(response.body() == "413 Payload Too Large: the request body exceeds 1024 bytes\n");
    CHECK_FALSE(response.keep_alive());
    CHECK(client.wait_for_close().closed);
  }
  SECTION("the limit is the endpoint's: 2 KiB is too much for JSON, not for an upload") {
    const std::string body(2048, 'x');
    client.send(request_text("POST", "/upload", "", body));
    CHECK(client.read_response().result_int() == 200);
    client.send(request_text("POST", "/json", "", body));
    CHECK(client.read_response().result_int() == 413);
  }
  SECTION("a chunked body is counted as it arrives") {
    client.send("POST /json HTTP/1.1\r\nHost: test\r\nTransfer-Encoding: chunked\r\n\r\n" +
                chunked(std::string(1000, 'x')) + chunked(std::string(1000, 'y')) + "0\r\n\r\n");
    CHECK(client.read_response().result_int() == 413);
    CHECK(client.wait_for_close().closed);
  }
  SECTION("with Expect: 100-continue, 413 comes instead of 100") {
    client.send(
        "POST /json HTTP/1.1\r\nHost: test\r\nContent-Length: 104857600\r\n"
        "Expect: 100-continue\r\n\r\n");
    CHECK(client.read_response().result_int() == 413);
  }
}

TEST_CASE("a header over the 8 KiB limit is answered 431") {
  RunningServer server(test_config(), echo);
  Client client(server.port());
  client.send(request_text("GET", "/", "X-Big: " + std::string(16 * 1024, 'a') + "\r\n"));
  const Response response = client.read_response();
  CHECK(response.result_int() == 431);
  CHECK_FALSE(response.keep_alive());
  CHECK(client.wait_for_close().closed);

  Client under(server.port());
  under.send(request_text("GET", "/", "X-Big: " + std::string(7 * 1024, 'a') + "\r\n"));
  CHECK(under.read_response().result_int() == 200);
}

TEST_CASE("malformed requests and ambiguous framing are answered 400 and closed") {
  RunningServer server(test_config(), echo);
  const std::string start = "POST / HTTP/1.1\r\nHost: test\r\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"Transfer-Encoding: gzip", start + "Transfer-Encoding: gzip\r\n\r\nhello"},
      {"gzip, then chunked",
       start + "Transfer-Encoding: gzip, chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n"},
      {"Transfer-Encoding twice",
       start + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"},
      {"chunked, then a Content-Length",
       start + "Transfer-Encoding: chunked\r\nContent-Length: 5\r\n\r\n5\r\nhello\r\n0\r\n\r\n"},
      {"a Content-Length, then chunked",
       start + "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n"},
      {"gzip and a Content-Length",
       start + "Transfer-Encoding: gzip\r\nContent-Length: 5\r\n\r\nhello"},
      {"two different Content-Lengths",
       start + "Content-Length: 5\r\nContent-Length: 6\r\n\r\nhello!"},
      {"one Content-Length twice", start + "Content-Length: 5\r\nContent-Length: 5\r\n\r\nhello"},
      {"a Content-Length list", start + "Content-Length: 5, 5\r\n\r\nhello"},
      {"a Content-Length that is not a number", start + "Content-Length: five\r\n\r\nhello"},
      {"chunked in HTTP/1.0",
       "POST / HTTP/1.0\r\nHost: test\r\nTransfer-Encoding: "
       "chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n"},
      {"a chunk size that is not hex", start + "Transfer-Encoding: chunked\r\n\r\nzz\r\nhello\r\n"},
      {"garbage", "this is not http\r\n\r\n"},
      {"a space in the target", "GET /a b HTTP/1.1\r\nHost: test\r\n\r\n"},
      {"no Host in HTTP/1.1", "GET / HTTP/1.1\r\n\r\n"},
      {"two Host fields", "GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n"},
  };
  for (const auto& [name, text] : cases) {
    INFO(name);
    Client client(server.port());
    client.send(text);
    const Response response = client.read_response();
    CHECK(response.result_int() == 400);
    CHECK_FALSE(response.keep_alive());
    CHECK(client.wait_for_close().closed);
  }
  Client after(server.port());
  after.send(request_text("GET", "/still-here"));
  CHECK(after.read_response().body() == "GET /still-here ");
  // HTTP/1.0 may leave the Host out.
  Client old(server.port());
  old.send("GET /old HTTP/1.0\r\n\r\n");
  CHECK(old.read_response().result_int() == 200);
}

TEST_CASE("a request that makes Beast throw closes its connection only, never the server") {
  std::vector<std::string> logged;
  std::mutex logged_mutex;
  Hooks hooks;
  hooks.error_log = [&](std::string_view message) {
    const std::lock_guard lock(logged_mutex);
    logged.emplace_back(message);
  };
  RunningServer server(test_config(), echo, hooks);
  // A chunked body whose trailer field is over 64 KiB: Beast's fields throw std::length_error
  // ("field value too large") from inside its read operation, before any answer.
  Client hostile(server.port());
  hostile.send("POST /echo HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: chunked\r\n\r\n0\r\nX: " +
               std::string(65600, 'a') + "\r\n\r\n");
  CHECK(hostile.wait_for_close().closed);
  // The server still serves, on a new connection and on one opened before.
  Client next(server.port());
  next.send(request_text("GET", "/after"));
  const Response after = next.read_response();
  CHECK(after.result_int() == 200);
  CHECK(after.body() == "GET /after ");
  const std::lock_guard lock(logged_mutex);
  REQUIRE(logged.size() == 1);
  CHECK_THAT(logged[0], Catch::Contains("field value too large"));
}

TEST_CASE("a client slower than the request deadline is cut off") {
  Config config = test_config();
  config.request_timeout = 300ms;
  RunningServer server(config, echo);
  Client client(server.port());
  std::string received;

  // 20 ms a byte: the 200-odd bytes would take seconds, the deadline cuts them off after ~15.
  SECTION("dripping the header") {
    const std::string header =
        request_text("GET", "/", "X-Padding: " + std::string(200, 'p') + "\r\n");
    const auto sent = client.drip(header, 20ms, received);
    REQUIRE(sent.has_value());
    CHECK(*sent < header.size());
  }
  SECTION("dripping the body") {
    client.send("POST / HTTP/1.1\r\nHost: test\r\nContent-Length: 200\r\n\r\n");
    const auto sent = client.drip(std::string(200, 'b'), 20ms, received);
    REQUIRE(sent.has_value());
    CHECK(*sent < 200);
  }
  SECTION("sending nothing at all") {
    const Closing closing = client.wait_for_close();
    CHECK(closing.closed);
    received = closing.received;
  }
  CHECK(received.empty());  // cut off without an answer
}

TEST_CASE("an idle persistent connection is closed after the keep-alive timeout") {
  Config config = test_config();
  config.keep_alive_timeout = 150ms;
  RunningServer server(config, echo);
  Client client(server.port());
  client.send(request_text("GET", "/"));
  CHECK(client.read_response().keep_alive());
  const Closing closing = client.wait_for_close();
  CHECK(closing.closed);
  CHECK(closing.received.empty());
}

TEST_CASE("over max_connections a connection is answered 503, and a closed one makes room") {
  Config config = test_config();
  config.max_connections = 2;
  RunningServer server(config, echo);
  Client first(server.port());
  Client second(server.port());
  for (Client* client : {&first, &second}) {
    client->send(request_text("GET", "/"));
    REQUIRE(client->read_response().result_int() == 200);
  }

  Client third(server.port());
  third.send(request_text("GET", "/"));
  const Response refused = third.read_response();
  CHECK(refused.result_int() == 503);
  CHECK_FALSE(refused.keep_alive());
  CHECK(third.wait_for_close().closed);

  // The server frees the place when it sees the close: until then newcomers still hear 503 (or,
  // while as many are being turned away, nothing).
  first.close();
  bool served = false;
  for (int attempt = 0; attempt < 200 && !served; ++attempt) {
    try {
      Client next(server.port());
      next.send(request_text("GET", "/"));
      served = next.read_response().result_int() == 200;
    } catch (const std::exception&) {
    }
    if (!served) std::this_thread::sleep_for(10ms);
  }
  CHECK(served);
}

TEST_CASE("when as many connections are being turned away, the next one is closed unanswered") {
  Config config = test_config();
  config.max_connections = 1;
  config.linger_timeout = kPatience;  // the turned-away client does not close; the server waits
  RunningServer server(config, echo);
  Client served(server.port());
  served.send(request_text("GET", "/"));
  REQUIRE(served.read_response().result_int() == 200);
  Client turned_away(server.port());
  REQUIRE(turned_away.read_response().result_int() == 503);

  Client refused(server.port());
  const Closing closing = refused.wait_for_close();
  CHECK(closing.closed);
  CHECK(closing.received.empty());
}

namespace {

// Lowers the process's file descriptor limit so that `last_allowed` is the highest descriptor
// and every lower one is taken: the next accept() fails with EMFILE.
class DescriptorsExhausted {
 public:
  explicit DescriptorsExhausted(int last_allowed) {
    REQUIRE(getrlimit(RLIMIT_NOFILE, &saved_) == 0);
    rlimit tight = saved_;
    tight.rlim_cur = static_cast<rlim_t>(last_allowed) + 1;
    REQUIRE(setrlimit(RLIMIT_NOFILE, &tight) == 0);
    for (int fd; (fd = ::dup(last_allowed)) >= 0;)
      fillers_.push_back(fd);
  }
  ~DescriptorsExhausted() { release(); }
  void release() {
    for (const int fd : fillers_)
      ::close(fd);
    fillers_.clear();
    setrlimit(RLIMIT_NOFILE, &saved_);
  }

 private:
  rlimit saved_{};
  std::vector<int> fillers_;
};

}  // namespace

TEST_CASE("accept errors back off, doubling to the maximum, and the server recovers") {
  Recorder log;
  Hooks hooks;
  hooks.error_log = [&log](std::string_view message) { log.add(std::string(message)); };
  Config config = test_config();
  config.accept_backoff_initial = 20ms;
  config.accept_backoff_max = 80ms;
  RunningServer server(config, echo, hooks);
  // Served before the shortage too. (This also lets UBSan see the accept path's types while it
  // can still open the pipe it checks them with.)
  Client before(server.port());
  before.send(request_text("GET", "/before"));
  REQUIRE(before.read_response().result_int() == 200);

  Client client;  // its socket is the last descriptor the process may have
  std::vector<std::string> lines;
  {
    DescriptorsExhausted exhausted(client.native_handle());
    client.connect(server.port());  // completed by the kernel; the server cannot accept it
    lines = log.wait_for(4);
  }
  REQUIRE(lines.size() >= 4);
  CHECK(lines[0] == "accept failed (Too many open files); retrying in 20 ms");
  CHECK(lines[1] == "accept failed (Too many open files); retrying in 40 ms");
  CHECK(lines[2] == "accept failed (Too many open files); retrying in 80 ms");
  CHECK(lines[3] == "accept failed (Too many open files); retrying in 80 ms");

  client.send(request_text("GET", "/recovered"));
  CHECK(client.read_response().body() == "GET /recovered ");
}
