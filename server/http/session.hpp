#pragma once
// The server's connections (internal to server/http; server.cpp has the listener): a Session
// reads requests under the limits and deadlines, hands each to the handler on its lane's workers
// and writes the answer; Connections counts and reaches the open ones; Shared is what the
// sessions share with the listener.
#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/serializer.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "server/http/server.hpp"
#include "server/http/work_queue.hpp"

namespace sunroute::http::detail {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using beast::error_code;
using Clock = std::chrono::steady_clock;

class Session;

// Every open connection, so that stop() can reach them, and the count that max_connections
// bounds. Sessions are added by the listener and removed when they close their socket.
class Connections {
 public:
  using Factory = std::function<std::shared_ptr<Session>(bool rejecting)>;

  // Makes a session that serves, or (over `limit`) one that only answers 503, or none when as
  // many are already answering 503.
  std::shared_ptr<Session> open(std::size_t limit, const Factory& make);

  // True when this removed the last open connection.
  bool close(const Session* session);

  std::vector<std::shared_ptr<Session>> snapshot() const;

 private:
  struct Entry {
    std::weak_ptr<Session> session;
    bool rejecting;
  };
  mutable std::mutex mutex_;
  std::unordered_map<const Session*, Entry> open_;
  std::size_t serving_ = 0;
  std::size_t rejecting_ = 0;
};

// What the sessions share with the listener. Declaration order is destruction order reversed:
// the io_context goes before `connections` (destroying it destroys the sessions still queued in
// it, which remove themselves), and the lanes before the io_context (their queued jobs hold
// work on it).
struct Shared {
  Shared(Config config_in, Handler handler_in, Hooks hooks_in);

  Config config;
  Handler handler;
  Hooks hooks;
  std::atomic<bool> stopping{false};
  Connections connections;
  std::function<void()> on_drained;  // the last connection closed after stop()
  net::io_context ioc;
  WorkQueue quick_lane;
  WorkQueue work_lane;

  // The hooks are application code called from the transport's threads, where an exception
  // would end the process: they are the edge, so their exceptions stop here.
  void log(std::string_view message) const noexcept;
  Response error_response(ErrorCode code, std::string_view detail, unsigned version,
                          bool keep_alive) const;
  void observe(const Request& request, const Response& response,
               std::chrono::microseconds duration) const;
  Lane lane_of(const Request& request) const noexcept;
};

// One connection. Everything but the handler call runs on the connection's strand; the session
// keeps itself alive through the shared_ptr each pending operation holds.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Shared& shared, tcp::socket socket, bool rejecting)
      : shared_(shared),
        stream_(std::move(socket)),
        queue_timer_(stream_.get_executor()),
        rejecting_(rejecting) {}

  ~Session();

  net::any_io_executor executor() { return stream_.get_executor(); }

  void start();

  // stop() was called: an idle connection closes now; one with a request in flight closes once
  // it has been answered (send() sees `stopping`).
  void on_stopping();

  // The drain time is over.
  void force_close() { close_now(); }

 private:
  enum class Phase { idle, reading, handling, writing, lingering, closed };

  void wait_for_request();
  void read_header();
  void on_header(error_code ec);
  void read_body();
  void on_read_error(error_code ec);
  void answer_body_too_large();
  void handle_request();
  // On the strand: the queue timeout passed before a worker took the request.
  void on_queue_timeout(WorkQueue::Ticket ticket);
  // 503 Busy with Retry-After; the connection stays open.
  void answer_busy(const std::string& detail);

  // On a worker thread. The session is the edge: a handler's exception becomes a 500.
  Response call_handler(const Request& request) const;

  // Transport errors leave the connection unsynchronised (the rest of the request is unread), so
  // they close it.
  void answer_error(ErrorCode code, std::string_view detail, bool keep_alive);
  void send(Response response, bool may_keep_alive);
  void on_write(error_code ec);

  // Closing a socket that still has unread input makes the kernel send a reset, and a reset can
  // destroy our answer before the client reads it (a 413 sent while the body is still coming).
  // So: stop sending, discard input until the client closes too or linger_timeout passes, close.
  void linger_close();
  void discard_input();
  void close_now();

  Shared& shared_;
  beast::tcp_stream stream_;
  net::steady_timer queue_timer_;            // a queued work-lane request's wait
  std::optional<WorkQueue::Ticket> queued_;  // that request, until a worker takes it
  beast::flat_buffer buffer_;  // input read ahead of the parser (a pipelined request, say)
  const bool rejecting_;
  Phase phase_ = Phase::idle;
  bool first_request_ = true;
  bool keep_alive_ = false;
  std::uint64_t body_limit_ = kDefaultBodyLimit;
  Clock::time_point request_start_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  std::shared_ptr<const Request> request_;
  std::optional<Response> response_;
  std::optional<bhttp::response_serializer<bhttp::string_body>> serializer_;  // of *response_
};

}  // namespace sunroute::http::detail
