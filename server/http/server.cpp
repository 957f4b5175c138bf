#include "server/http/server.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/string.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/rfc7230.hpp>
#include <boost/beast/http/serializer.hpp>
#include <boost/beast/http/write.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

namespace sunroute::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using beast::error_code;
using Clock = std::chrono::steady_clock;

Response plain_error_response(ErrorCode code, std::string_view detail, unsigned version,
                              bool keep_alive) {
  const unsigned status = error_info(code).http_status;
  Response response{static_cast<bhttp::status>(status), version};
  response.set(bhttp::field::content_type, "text/plain; charset=utf-8");
  const beast::string_view reason = bhttp::obsolete_reason(static_cast<bhttp::status>(status));
  std::string& body = response.body();
  body = std::to_string(status);
  body += ' ';
  body.append(reason.data(), reason.size());
  body += ": ";
  body += detail;
  body += '\n';
  response.keep_alive(keep_alive);
  response.prepare_payload();
  return response;
}

namespace {

// Bytes asked of the socket when waiting for a request to begin, and when discarding input
// before a close. The parser reads more as it needs it.
constexpr std::size_t kReadChunk = 4096;

constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";

// Framing that Beast 1.74 accepts but that lets a proxy in front of the server and the server
// disagree on where a request ends (request smuggling, RFC 9112 section 11.2). Beast itself
// already refuses different Content-Length values and a chunked Transfer-Encoding with a
// Content-Length; it treats any other Transfer-Encoding as "no body".
std::optional<std::string_view> framing_problem(const bhttp::request_header<>& header) {
  std::size_t content_lengths = 0;
  std::size_t transfer_encodings = 0;
  bool content_length_is_list = false;
  beast::string_view transfer_encoding;
  for (const auto& field : header) {
    if (field.name() == bhttp::field::content_length) {
      ++content_lengths;
      content_length_is_list =
          content_length_is_list || field.value().find(',') != field.value().npos;
    } else if (field.name() == bhttp::field::transfer_encoding) {
      ++transfer_encodings;
      transfer_encoding = field.value();
    }
  }
  if (content_lengths > 1 || content_length_is_list) return "more than one Content-Length";
  if (transfer_encodings == 0) return std::nullopt;
  if (transfer_encodings > 1) return "more than one Transfer-Encoding";
  if (content_lengths == 1) return "both Transfer-Encoding and Content-Length";
  // The parser trims the value; coding names are case-insensitive (RFC 9112 section 7).
  if (!beast::iequals(transfer_encoding, "chunked"))
    return "a Transfer-Encoding other than chunked";
  if (header.version() < 11) return "Transfer-Encoding in an HTTP/1.0 request";
  return std::nullopt;
}

bool expects_continue(const bhttp::request_header<>& header) {
  return header.version() >= 11 && beast::iequals(header[bhttp::field::expect], "100-continue");
}

bool asks_to_close(const Response& response) {
  return bhttp::token_list{response[bhttp::field::connection]}.exists("close");
}

// Makes the header describe the body that will be written: Beast writes a string_body as it is.
void frame(Response& response, bool head_request) {
  const unsigned status = response.result_int();
  if (status / 100 == 1 || status == 204 || status == 304) {
    // These never have a body (RFC 9110 section 6.4.1); a 304's Content-Length, if the handler
    // set one, describes the representation and may stay.
    response.body().clear();
    response.erase(bhttp::field::transfer_encoding);
    if (status != 304) response.erase(bhttp::field::content_length);
    return;
  }
  // A HEAD answer may state the size of what GET would send; only its header is written.
  if (head_request && response.has_content_length()) return;
  response.prepare_payload();
}

class Session;

// Every open connection, so that stop() can reach them, and the count that max_connections
// bounds. Sessions are added by the listener and removed when they close their socket.
class Connections {
 public:
  using Factory = std::function<std::shared_ptr<Session>(bool rejecting)>;

  // Makes a session that serves, or (over `limit`) one that only answers 503, or none when as
  // many are already answering 503.
  std::shared_ptr<Session> open(std::size_t limit, const Factory& make) {
    std::lock_guard lock(mutex_);
    bool rejecting = false;
    if (serving_ >= limit) {
      if (rejecting_ >= limit) return nullptr;
      rejecting = true;
    }
    std::shared_ptr<Session> session = make(rejecting);
    open_.emplace(session.get(), Entry{session, rejecting});
    ++(rejecting ? rejecting_ : serving_);
    return session;
  }

  // True when this removed the last open connection.
  bool close(const Session* session) {
    std::lock_guard lock(mutex_);
    const auto entry = open_.find(session);
    if (entry == open_.end()) return false;
    --(entry->second.rejecting ? rejecting_ : serving_);
    open_.erase(entry);
    return open_.empty();
  }

  std::vector<std::shared_ptr<Session>> snapshot() const {
    std::lock_guard lock(mutex_);
    std::vector<std::shared_ptr<Session>> sessions;
    for (const auto& [key, entry] : open_) {
      // A session whose last owner is letting go is closed already.
      if (auto session = entry.session.lock()) sessions.push_back(std::move(session));
    }
    return sessions;
  }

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

std::size_t worker_count(const Config& config) {
  if (config.worker_threads > 0) return config.worker_threads;
  // More workers than cores: a handler that writes waits for its group commit's fsync, off the
  // CPU. On 2 cores, 2 workers gave 2,200 static routes/s (p99 57 ms at 64 connections), 8 gave
  // 3,600/s (p99 29 ms), 16 and 32 no more (docs/PERFORMANCE.md).
  return kWorkersPerCore * std::max(1u, std::thread::hardware_concurrency());
}

// What the sessions share with the listener. Declaration order is destruction order reversed:
// the io_context goes before `connections` (destroying it destroys the sessions still queued in
// it, which remove themselves), and the workers before the io_context (their queued tasks hold
// work on it).
struct Shared {
  Shared(Config config_in, Handler handler_in, Hooks hooks_in)
      : config(std::move(config_in)),
        handler(std::move(handler_in)),
        hooks(std::move(hooks_in)),
        ioc(static_cast<int>(config.io_threads)),
        workers(worker_count(config)) {}

  Config config;
  Handler handler;
  Hooks hooks;
  std::atomic<bool> stopping{false};
  Connections connections;
  std::function<void()> on_drained;  // the last connection closed after stop()
  net::io_context ioc;
  net::thread_pool workers;

  // The hooks are application code called from the transport's threads, where an exception
  // would end the process: they are the edge, so their exceptions stop here.
  void log(std::string_view message) const noexcept {
    if (!hooks.error_log) return;
    try {
      hooks.error_log(message);
    } catch (...) {
      // Nowhere left to report that the log itself failed.
    }
  }

  Response error_response(ErrorCode code, std::string_view detail, unsigned version,
                          bool keep_alive) const {
    if (hooks.error_responder) {
      try {
        return hooks.error_responder(code, detail, version, keep_alive);
      } catch (const std::exception& error) {
        log(std::string("the error responder failed: ") + error.what());
      } catch (...) {
        log("the error responder failed");
      }
    }
    return plain_error_response(code, detail, version, keep_alive);
  }

  void observe(const Request& request, const Response& response,
               std::chrono::microseconds duration) const {
    if (!hooks.observer) return;
    try {
      hooks.observer(request, response, duration);
    } catch (const std::exception& error) {
      log(std::string("the observer failed: ") + error.what());
    } catch (...) {
      log("the observer failed");
    }
  }
};

// One connection. Everything but the handler call runs on the connection's strand; the session
// keeps itself alive through the shared_ptr each pending operation holds.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Shared& shared, tcp::socket socket, bool rejecting)
      : shared_(shared), stream_(std::move(socket)), rejecting_(rejecting) {}

  ~Session() {
    // Only reached without close_now() when the io_context is torn down with work queued.
    shared_.connections.close(this);
  }

  net::any_io_executor executor() { return stream_.get_executor(); }

  void start() {
    request_start_ = Clock::now();
    if (rejecting_) return answer_error(ErrorCode::unavailable, "too many connections", false);
    // A connection's first request is due within request_timeout of the accept: connecting and
    // then saying nothing is the slowest drip of all.
    stream_.expires_after(shared_.config.request_timeout);
    wait_for_request();
  }

  // stop() was called: an idle connection closes now; one with a request in flight closes once
  // it has been answered (send() sees `stopping`).
  void on_stopping() {
    if (phase_ == Phase::idle) stream_.cancel();
  }

  // The drain time is over.
  void force_close() { close_now(); }

 private:
  enum class Phase { idle, reading, handling, writing, lingering, closed };

  void wait_for_request() {
    if (shared_.stopping) return close_now();
    phase_ = Phase::idle;
    parser_.emplace();
    parser_->header_limit(shared_.config.header_limit);
    // Beast 1.74 compares a Content-Length with an absent limit (boost::none) as if the limit
    // were below it, so "no limit until the header is in" is the largest number instead.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    if (buffer_.size() > 0) return read_header();  // the client sent it along with the last one
    if (!first_request_) stream_.expires_after(shared_.config.keep_alive_timeout);
    stream_.async_read_some(buffer_.prepare(kReadChunk),
                            [self = shared_from_this()](error_code ec, std::size_t bytes) {
                              // Idle timeout, the client left, or stop(): nobody to answer.
                              if (ec) return self->close_now();
                              self->buffer_.commit(bytes);
                              self->read_header();
                            });
  }

  void read_header() {
    phase_ = Phase::reading;
    request_start_ = Clock::now();
    if (first_request_) {
      first_request_ = false;  // its deadline has run since the accept
    } else {
      stream_.expires_after(shared_.config.request_timeout);
    }
    bhttp::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(error_code ec) {
    if (ec) return on_read_error(ec);
    const bhttp::request_header<>& header = parser_->get();
    if (auto problem = framing_problem(header))
      return answer_error(ErrorCode::bad_request, *problem, false);
    body_limit_ = kDefaultBodyLimit;
    if (shared_.hooks.body_limit) {
      try {
        body_limit_ = shared_.hooks.body_limit(header);
      } catch (const std::exception& error) {
        shared_.log(std::string("the body limit hook failed: ") + error.what());
        return answer_error(ErrorCode::internal, "internal error", false);
      } catch (...) {
        shared_.log("the body limit hook failed");
        return answer_error(ErrorCode::internal, "internal error", false);
      }
    }
    const auto content_length = parser_->content_length();
    if (content_length && *content_length > body_limit_) return answer_body_too_large();
    parser_->body_limit(body_limit_);  // enforced by the parser for a chunked body
    if (parser_->is_done()) return handle_request();
    if (!expects_continue(header)) return read_body();
    // The client waits for this before it sends the body (curl does, for large uploads).
    net::async_write(stream_, net::buffer(kContinue.data(), kContinue.size()),
                     [self = shared_from_this()](error_code write_error, std::size_t) {
                       if (write_error) return self->close_now();
                       self->read_body();
                     });
  }

  void read_body() {
    bhttp::async_read(stream_, buffer_, *parser_,
                      [self = shared_from_this()](error_code ec, std::size_t) {
                        if (ec) return self->on_read_error(ec);
                        self->handle_request();
                      });
  }

  void on_read_error(error_code ec) {
    if (ec == bhttp::error::header_limit) {
      return answer_error(
          ErrorCode::headers_too_large,
          "the request header exceeds " + std::to_string(shared_.config.header_limit) + " bytes",
          false);
    }
    if (ec == bhttp::error::body_limit) return answer_body_too_large();
    const bool client_left =
        ec == bhttp::error::end_of_stream || ec == bhttp::error::partial_message;
    if (ec.category() == bhttp::make_error_code(bhttp::error::bad_method).category() &&
        !client_left) {
      return answer_error(ErrorCode::bad_request, "malformed request: " + ec.message(), false);
    }
    // The deadline passed (the stream has closed the socket), the client left, or a socket error.
    close_now();
  }

  void answer_body_too_large() {
    answer_error(ErrorCode::too_big,
                 "the request body exceeds " + std::to_string(body_limit_) + " bytes", false);
  }

  void handle_request() {
    phase_ = Phase::handling;
    request_ = std::make_shared<Request>(parser_->release());
    parser_.reset();
    // The work guard keeps run() from returning while the handler runs, so that its answer is
    // still written (or, after the drain time, dropped) on the io_context.
    net::post(shared_.workers,
              [self = shared_from_this(), request = request_, strand = stream_.get_executor(),
               work = net::make_work_guard(shared_.ioc)]() mutable {
                Response response = self->call_handler(*request);
                net::post(strand, [self, response = std::move(response)]() mutable {
                  self->send(std::move(response), true);
                });
              });
  }

  // On a worker thread. The session is the edge: a handler's exception becomes a 500.
  Response call_handler(const Request& request) const {
    try {
      return shared_.handler(request);
    } catch (const std::exception& error) {
      shared_.log(std::string("the handler failed on ") + std::string(request.target()) + ": " +
                  error.what());
    } catch (...) {
      shared_.log("the handler failed on " + std::string(request.target()));
    }
    return shared_.error_response(ErrorCode::internal, "internal error", request.version(),
                                  request.keep_alive());
  }

  // Transport errors leave the connection unsynchronised (the rest of the request is unread), so
  // they close it.
  void answer_error(ErrorCode code, std::string_view detail, bool keep_alive) {
    request_ = std::make_shared<Request>(parser_ ? parser_->release() : Request{});
    parser_.reset();
    send(shared_.error_response(code, detail, request_->version(), keep_alive), keep_alive);
  }

  void send(Response response, bool may_keep_alive) {
    if (phase_ == Phase::closed) return;  // the drain time ran out while the handler ran
    phase_ = Phase::writing;
    const Request& request = *request_;
    response.version(request.version());
    keep_alive_ =
        may_keep_alive && request.keep_alive() && !asks_to_close(response) && !shared_.stopping;
    response.keep_alive(keep_alive_);
    const bool head_request = request.method() == bhttp::verb::head;
    frame(response, head_request);
    serializer_.reset();
    response_.emplace(std::move(response));
    serializer_.emplace(*response_);
    stream_.expires_after(shared_.config.write_timeout);
    auto on_write = [self = shared_from_this()](error_code ec, std::size_t) { self->on_write(ec); };
    if (head_request) {
      bhttp::async_write_header(stream_, *serializer_, std::move(on_write));
    } else {
      bhttp::async_write(stream_, *serializer_, std::move(on_write));
    }
  }

  void on_write(error_code ec) {
    shared_.observe(
        *request_, *response_,
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - request_start_));
    serializer_.reset();
    response_.reset();
    request_.reset();
    if (ec || phase_ == Phase::closed) return close_now();
    if (!keep_alive_ || shared_.stopping) return linger_close();
    wait_for_request();
  }

  // Closing a socket that still has unread input makes the kernel send a reset, and a reset can
  // destroy our answer before the client reads it (a 413 sent while the body is still coming).
  // So: stop sending, discard input until the client closes too or linger_timeout passes, close.
  void linger_close() {
    phase_ = Phase::lingering;
    error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (ec) return close_now();
    stream_.expires_after(shared_.config.linger_timeout);
    discard_input();
  }

  void discard_input() {
    buffer_.clear();
    stream_.async_read_some(buffer_.prepare(kReadChunk),
                            [self = shared_from_this()](error_code ec, std::size_t) {
                              if (ec) return self->close_now();
                              self->discard_input();
                            });
  }

  void close_now() {
    if (phase_ == Phase::closed) return;
    phase_ = Phase::closed;
    error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
    if (shared_.connections.close(this) && shared_.stopping) shared_.on_drained();
  }

  Shared& shared_;
  beast::tcp_stream stream_;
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

}  // namespace

// The listener. Its own work (accepting, backing off, signals, the drain deadline) runs on
// `strand`; members after `shared` are destroyed before its io_context.
struct Server::Impl {
  Impl(Config config, Handler handler, Hooks hooks)
      : shared(std::move(config), std::move(handler), std::move(hooks)),
        strand(net::make_strand(shared.ioc)),
        acceptor(strand),
        backoff_timer(strand),
        drain_timer(strand),
        signals(strand),
        backoff(shared.config.accept_backoff_initial) {
    const tcp::endpoint endpoint{net::ip::make_address(shared.config.address), shared.config.port};
    acceptor.open(endpoint.protocol());
    // A restarted server can bind while connections of the previous one are in TIME_WAIT.
    acceptor.set_option(net::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen(net::socket_base::max_listen_connections);
    port = acceptor.local_endpoint().port();
    shared.on_drained = [this] { net::post(strand, [this] { drain_timer.cancel(); }); };
  }

  void run() {
    net::post(strand, [this] {
      if (shared.stopping) return;
      if (shared.config.handle_signals) {
        signals.add(SIGINT);
        signals.add(SIGTERM);
        signals.async_wait([this](error_code ec, int) {
          if (!ec) stop();
        });
      }
      accept();
    });
    std::vector<std::thread> threads;
    for (std::size_t i = 1; i < shared.config.io_threads; ++i) {
      threads.emplace_back([this] { shared.ioc.run(); });
    }
    shared.ioc.run();
    for (std::thread& thread : threads)
      thread.join();
  }

  void stop() {
    if (shared.stopping.exchange(true)) return;
    net::post(strand, [this] { begin_shutdown(); });
  }

  void accept() {
    if (shared.stopping) return;
    acceptor.async_accept(net::make_strand(shared.ioc), [this](error_code ec, tcp::socket socket) {
      on_accept(ec, std::move(socket));
    });
  }

  void on_accept(error_code ec, tcp::socket socket) {
    if (shared.stopping) return;  // a socket accepted meanwhile closes unanswered
    // The client gave up before we accepted: its problem, not a shortage of ours.
    if (ec == net::error::connection_aborted) return accept();
    if (ec) {
      shared.log("accept failed (" + ec.message() + "); retrying in " +
                 std::to_string(backoff.count()) + " ms");
      backoff_timer.expires_after(backoff);
      backoff = std::min(backoff * 2, shared.config.accept_backoff_max);
      backoff_timer.async_wait([this](error_code wait_error) {
        if (!wait_error) accept();
      });
      return;
    }
    backoff = shared.config.accept_backoff_initial;
    admit(std::move(socket));
    accept();
  }

  void admit(tcp::socket socket) {
    error_code ignored;
    // Answers are written whole; waiting to coalesce them only adds latency.
    socket.set_option(tcp::no_delay(true), ignored);
    auto session = shared.connections.open(shared.config.max_connections, [&](bool rejecting) {
      return std::make_shared<Session>(shared, std::move(socket), rejecting);
    });
    if (!session) return;  // refused: the socket closes as it goes out of scope
    net::post(session->executor(), [session] { session->start(); });
  }

  void begin_shutdown() {
    error_code ignored;
    acceptor.close(ignored);
    backoff_timer.cancel();
    signals.cancel(ignored);
    signals.clear(ignored);
    const auto sessions = shared.connections.snapshot();
    if (sessions.empty()) return;
    // Cancelled by on_drained when the last connection closes before it fires.
    drain_timer.expires_after(shared.config.drain_timeout);
    drain_timer.async_wait([this](error_code ec) {
      if (ec) return;
      const auto left = shared.connections.snapshot();
      shared.log("drain time over: closing " + std::to_string(left.size()) + " connections");
      for (const auto& session : left) {
        net::post(session->executor(), [session] { session->force_close(); });
      }
    });
    for (const auto& session : sessions) {
      net::post(session->executor(), [session] { session->on_stopping(); });
    }
  }

  Shared shared;
  net::strand<net::io_context::executor_type> strand;
  tcp::acceptor acceptor;
  net::steady_timer backoff_timer;
  net::steady_timer drain_timer;
  net::signal_set signals;
  std::chrono::milliseconds backoff;  // the wait after the next accept error
  std::uint16_t port = 0;
};

namespace {

Config checked(Config config) {
  if (config.io_threads == 0) throw std::invalid_argument("Config::io_threads must be at least 1");
  return config;
}

}  // namespace

Server::Server(Config config, Handler handler, Hooks hooks) {
  if (!handler) throw std::invalid_argument("Server needs a handler");
  impl_ = std::make_unique<Impl>(checked(std::move(config)), std::move(handler), std::move(hooks));
}

Server::~Server() = default;

void Server::run() {
  impl_->run();
}

void Server::stop() {
  impl_->stop();
}

std::uint16_t Server::port() const {
  return impl_->port;
}

}  // namespace sunroute::http
