#pragma once
// The HTTP/1.1 transport of `sunroute serve`: an asynchronous Boost.Beast server that reads
// requests under limits and deadlines, hands each complete request to a pure application function
// on a worker pool, and writes the answer back. It knows no routes; docs/HTTP-SERVER.md.
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace sunroute::http {

using Request = boost::beast::http::request<boost::beast::http::string_body>;
using Response = boost::beast::http::response<boost::beast::http::string_body>;

// The application: no I/O of its own. Called on a worker thread of a lane, several at once.
using Handler = std::function<Response(const Request&)>;

// The largest body, in bytes, accepted for a request, decided from its header alone before any of
// the body is read (so an upload endpoint may allow more than a JSON one).
using BodyLimit = std::function<std::uint64_t(const boost::beast::http::request_header<>&)>;

// Builds the answers the transport gives by itself (bad_request, too_big, headers_too_large,
// internal, unavailable, busy: codes of the one table, core/error.hpp), so that the API layer can
// make them application/problem+json. `version` is the request's HTTP version (11 when it is
// unknown); the transport frames the response (Content-Length, Connection) afterwards.
using ErrorResponder = std::function<Response(ErrorCode code, std::string_view detail,
                                              unsigned version, bool keep_alive)>;

// Called once per response written (or attempted), on an I/O thread, so it must be quick: the
// access log line and metrics. `duration` runs from the request's first byte to the end of the
// write. For answers the transport gives by itself, the request holds what was parsed before the
// error (possibly nothing: an empty target).
using Observer =
    std::function<void(const Request&, const Response&, std::chrono::microseconds duration)>;

// Problems no client is told about: accept errors, exceptions from the handler or the hooks.
using ErrorLog = std::function<void(std::string_view message)>;

// Which of the two worker lanes runs a request, decided from its header alone. The quick lane
// is for what answers in milliseconds (health, metrics, files, reads): it never waits behind the
// work lane, where searches and uploads may run for seconds and queue up.
enum class Lane { quick, work };
using LaneOf = std::function<Lane(const boost::beast::http::request_header<>&)>;

// Called once, on the listener's thread, when the drain time is over and handler calls are still
// running: the application makes them return soon (the API interrupts imports in flight).
using Cancel = std::function<void()>;

inline constexpr std::uint64_t kDefaultBodyLimit = 1024 * 1024;  // bytes

// Default worker threads per hardware thread: handlers also wait on the database's commits.
inline constexpr unsigned kWorkersPerCore = 4;

struct Config {
  std::string address = "127.0.0.1";  // an IPv4 or IPv6 literal
  std::uint16_t port = 8080;          // 0: the system picks a free one; see Server::port()
  std::size_t io_threads = 1;         // run the sockets; one serves thousands of connections
  std::size_t worker_threads = 0;     // run the work lane; 0: kWorkersPerCore per hardware thread
  std::size_t quick_threads = 0;      // run the quick lane; 0: two per hardware thread
  // A work-lane request that no worker has started within this is answered 503 Busy with
  // Retry-After (instead of waiting until its client gives up); so is one that finds
  // `queue_limit` requests waiting already (0: no bound but the timeout).
  std::chrono::milliseconds queue_timeout = std::chrono::seconds(2);
  std::size_t queue_limit = 1024;
  // Connections being served at once. One over it is answered 503 and closed; when as many again
  // are already being turned away, further ones are closed without an answer.
  std::size_t max_connections = 1024;
  std::uint32_t header_limit = 8 * 1024;  // bytes, request line and fields; over it: 431
  // The whole request, header and body, must arrive within this from its first byte (from the
  // accept, for a connection's first request); a slow-drip client is cut off.
  std::chrono::milliseconds request_timeout = std::chrono::seconds(30);
  // How long a persistent connection may wait, idle, for its next request.
  std::chrono::milliseconds keep_alive_timeout = std::chrono::seconds(60);
  std::chrono::milliseconds write_timeout = std::chrono::seconds(30);  // one whole response
  // Before closing after an answer, the server stops sending and reads for up to this long what
  // the client still sends, so that the client is not reset before it reads the answer.
  std::chrono::milliseconds linger_timeout = std::chrono::seconds(2);
  // After stop(), requests in flight have this long to be answered; then every connection closes
  // and Hooks::cancel asks the handler calls still running to give up.
  std::chrono::milliseconds drain_timeout = std::chrono::seconds(10);
  // How long after the drain time handler calls still running get to return (after
  // Hooks::cancel); then run() returns without them and they are abandoned (Server::abandoned).
  std::chrono::milliseconds cancel_grace = std::chrono::seconds(1);
  // After an accept error (for example out of file descriptors) the listener waits this long,
  // doubling up to the maximum, instead of retrying at once in a busy loop.
  std::chrono::milliseconds accept_backoff_initial = std::chrono::milliseconds(50);
  std::chrono::milliseconds accept_backoff_max = std::chrono::seconds(1);
  bool handle_signals = false;  // SIGINT and SIGTERM call stop() while run() runs
};

// Every hook is optional. Hooks are called from several threads at once.
struct Hooks {
  BodyLimit body_limit;            // empty: kDefaultBodyLimit for every request
  LaneOf lane;                     // empty: every request on the work lane
  ErrorResponder error_responder;  // empty: plain_error_response
  Observer observer;
  ErrorLog error_log;
  Cancel cancel;
};

// The default ErrorResponder: text/plain, "413 Payload Too Large: <detail>".
Response plain_error_response(ErrorCode code, std::string_view detail, unsigned version,
                              bool keep_alive);

// Lifecycle: construct (binds and listens, or throws boost::system::system_error), run() on one
// thread until stop(), destroy. A Server runs once.
class Server {
 public:
  Server(Config config, Handler handler, Hooks hooks = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Serves until stop() (or a signal), then drains: returns when every connection has closed and
  // every handler call has returned, and at the latest drain_timeout + cancel_grace after stop():
  // handler calls still running then are abandoned (see abandoned()).
  void run();

  // Handler calls that were still running when run() returned. When there are any, the destructor
  // does not wait for them: it leaves the worker threads and what they use (the io_context, the
  // handler and hooks) alive, so the caller must keep what the handler uses alive too, or end the
  // process (sunroute serve exits at once).
  std::size_t abandoned() const;

  // Stops accepting, closes idle connections, lets requests in flight finish within
  // Config::drain_timeout. Returns at once; from any thread, any number of times, even before
  // run().
  void stop();

  // The bound port (useful with Config::port 0).
  std::uint16_t port() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunroute::http
