#pragma once
// What the HTTP tests share: a server running on its own thread on 127.0.0.1 and a free port, a
// raw TCP client whose every wait is bounded (so a broken server fails a test instead of hanging
// it), and a gate that a handler waits at until the test opens it.
#include "server/http/server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace sunroute::test {

using namespace std::chrono_literals;

// The longest any test waits for something that should happen; reaching it is a failure.
inline constexpr std::chrono::milliseconds kPatience = 5s;

// Short deadlines so that the suite runs in seconds; a test that checks one sets it shorter.
http::Config test_config();

// A handler answering 200 with "METHOD TARGET BODY".
http::Response echo(const http::Request& request);

http::Response text_response(unsigned status, std::string body, unsigned version = 11);

std::string to_string(boost::beast::string_view text);

class RunningServer {
 public:
  RunningServer(http::Config config, http::Handler handler, http::Hooks hooks = {});
  ~RunningServer();  // stop(), then waits for run() to return
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  std::uint16_t port() const { return server_.port(); }
  void stop() { server_.stop(); }
  std::size_t abandoned() const { return server_.abandoned(); }
  // True when run() returned within `limit`.
  bool wait_until_stopped(std::chrono::milliseconds limit = kPatience);

 private:
  http::Server server_;
  std::promise<void> stopped_;
  std::future<void> stopped_future_;
  std::thread thread_;
};

// How a wait for the server to close the connection ended.
struct Closing {
  bool closed = false;   // end of stream or reset, within kPatience
  std::string received;  // what came before
};

class Client {
 public:
  Client();                             // a socket, not connected yet
  explicit Client(std::uint16_t port);  // connects at once; throws if it cannot

  void connect(std::uint16_t port);
  int native_handle() { return socket_.native_handle(); }

  void send(std::string_view bytes);
  // One response; `head` for the answer to a HEAD request (a header only). Throws when no
  // complete response arrives within kPatience.
  http::Response read_response(bool head = false);
  Closing wait_for_close();
  // Sends `bytes` one at a time, `gap` apart, until the server closes the connection. Returns how
  // many were sent by then, or nothing if all were sent and the connection stayed open.
  std::optional<std::size_t> drip(std::string_view bytes, std::chrono::milliseconds gap,
                                  std::string& received);
  void close();

 private:
  template <class Start>
  boost::system::error_code await(Start start, std::chrono::milliseconds limit);

  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::socket socket_;
  boost::beast::flat_buffer buffer_;
};

// "GET /target HTTP/1.1" and a Host, then `fields` (each ending in CRLF), then the blank line.
std::string request_text(std::string_view method, std::string_view target,
                         std::string_view fields = "", std::string_view body = "",
                         std::string_view version = "HTTP/1.1");

// A door that a handler waits at. Shared by the test and the handler; a handler waits at most
// kPatience * 2, so that a failed test still ends.
class Gate {
 public:
  void open();
  // For the handler: announces it is waiting, then waits for open().
  void pass();
  // For the test: waits until `count` handlers have called pass().
  bool wait_for_arrivals(std::size_t count = 1);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t arrivals_ = 0;
  bool open_ = false;
};

// Collects strings from threads of the server (the error log, the observer).
class Recorder {
 public:
  void add(std::string line);
  // Waits until at least `count` lines are in; returns them all.
  std::vector<std::string> wait_for(std::size_t count);
  std::vector<std::string> lines();

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> lines_;
};

}  // namespace sunroute::test
