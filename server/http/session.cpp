#include "server/http/session.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>

#include <algorithm>
#include <exception>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "server/http/framing.hpp"

namespace sunroute::http::detail {
namespace {

// Bytes asked of the socket when waiting for a request to begin, and when discarding input
// before a close. The parser reads more as it needs it.
constexpr std::size_t kReadChunk = 4096;

unsigned cores() {
  return std::max(1u, std::thread::hardware_concurrency());
}

std::size_t worker_count(const Config& config) {
  if (config.worker_threads > 0) return config.worker_threads;
  // More workers than cores: a handler that writes waits for its group commit's fsync, off the
  // CPU. On 2 cores, 2 workers gave 2,200 static routes/s (p99 57 ms at 64 connections), 8 gave
  // 3,600/s (p99 29 ms), 16 and 32 no more (docs/PERFORMANCE.md).
  return kWorkersPerCore * cores();
}

std::size_t quick_count(const Config& config) {
  // Reads wait on little but a pooled reader connection: two per core keep one busy while the
  // other waits.
  return config.quick_threads > 0 ? config.quick_threads : 2 * cores();
}

// Whole seconds, at least one: what Retry-After says after a queue timeout.
std::string retry_after(std::chrono::milliseconds timeout) {
  return std::to_string(std::max<std::int64_t>(1, (timeout.count() + 999) / 1000));
}

}  // namespace

std::shared_ptr<Session> Connections::open(std::size_t limit, const Factory& make) {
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

bool Connections::close(const Session* session) {
  std::lock_guard lock(mutex_);
  const auto entry = open_.find(session);
  if (entry == open_.end()) return false;
  --(entry->second.rejecting ? rejecting_ : serving_);
  open_.erase(entry);
  return open_.empty();
}

std::vector<std::shared_ptr<Session>> Connections::snapshot() const {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Session>> sessions;
  for (const auto& [key, entry] : open_) {
    // A session whose last owner is letting go is closed already.
    if (auto session = entry.session.lock()) sessions.push_back(std::move(session));
  }
  return sessions;
}

Shared::Shared(Config config_in, Handler handler_in, Hooks hooks_in)
    : config(std::move(config_in)),
      handler(std::move(handler_in)),
      hooks(std::move(hooks_in)),
      ioc(static_cast<int>(config.io_threads)),
      quick_lane(quick_count(config), 0),
      work_lane(worker_count(config), config.queue_limit) {}

void Shared::log(std::string_view message) const noexcept {
  if (!hooks.error_log) return;
  try {
    hooks.error_log(message);
  } catch (...) {
    // Nowhere left to report that the log itself failed.
  }
}

Response Shared::error_response(ErrorCode code, std::string_view detail, unsigned version,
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

void Shared::observe(const Request& request, const Response& response,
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

Lane Shared::lane_of(const Request& request) const noexcept {
  if (!hooks.lane) return Lane::work;
  try {
    return hooks.lane(request.base());
  } catch (const std::exception& error) {
    log(std::string("the lane hook failed: ") + error.what());
  } catch (...) {
    log("the lane hook failed");
  }
  return Lane::work;
}

Session::~Session() {
  // Only reached without close_now() when the io_context is torn down with work queued.
  shared_.connections.close(this);
}

void Session::start() {
  request_start_ = Clock::now();
  if (rejecting_) return answer_error(ErrorCode::unavailable, "too many connections", false);
  // A connection's first request is due within request_timeout of the accept: connecting and
  // then saying nothing is the slowest drip of all.
  stream_.expires_after(shared_.config.request_timeout);
  wait_for_request();
}

void Session::on_stopping() {
  if (phase_ == Phase::idle) stream_.cancel();
}

void Session::wait_for_request() {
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

void Session::read_header() {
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

void Session::on_header(error_code ec) {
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

void Session::read_body() {
  bhttp::async_read(stream_, buffer_, *parser_,
                    [self = shared_from_this()](error_code ec, std::size_t) {
                      if (ec) return self->on_read_error(ec);
                      self->handle_request();
                    });
}

void Session::on_read_error(error_code ec) {
  if (ec == bhttp::error::header_limit) {
    return answer_error(
        ErrorCode::headers_too_large,
        "the request header exceeds " + std::to_string(shared_.config.header_limit) + " bytes",
        false);
  }
  if (ec == bhttp::error::body_limit) return answer_body_too_large();
  const bool client_left = ec == bhttp::error::end_of_stream || ec == bhttp::error::partial_message;
  if (ec.category() == bhttp::make_error_code(bhttp::error::bad_method).category() &&
      !client_left) {
    return answer_error(ErrorCode::bad_request, "malformed request: " + ec.message(), false);
  }
  // The deadline passed (the stream has closed the socket), the client left, or a socket error.
  close_now();
}

void Session::answer_body_too_large() {
  answer_error(ErrorCode::too_big,
               "the request body exceeds " + std::to_string(body_limit_) + " bytes", false);
}

void Session::handle_request() {
  phase_ = Phase::handling;
  request_ = std::make_shared<Request>(parser_->release());
  parser_.reset();
  // The work guard keeps run() from returning while the handler runs (or waits to), so that its
  // answer is still written (or, after the drain time, dropped) on the io_context.
  auto job = [self = shared_from_this(), request = request_, strand = stream_.get_executor(),
              work = net::make_work_guard(shared_.ioc)]() mutable {
    Response response = self->call_handler(*request);
    net::post(strand, [self, response = std::move(response)]() mutable {
      self->send(std::move(response), true);
    });
  };
  if (shared_.lane_of(*request_) == Lane::quick) {
    if (shared_.quick_lane.submit(std::move(job))) return;
    return answer_error(ErrorCode::unavailable, "the server is stopping", false);
  }
  queued_ = shared_.work_lane.submit(std::move(job));
  if (!queued_) {
    return answer_busy("all " + std::to_string(shared_.work_lane.threads()) +
                       " workers are taken and " + std::to_string(shared_.config.queue_limit) +
                       " requests are waiting already");
  }
  queue_timer_.expires_after(shared_.config.queue_timeout);
  queue_timer_.async_wait([self = shared_from_this(), ticket = *queued_](error_code ec) {
    if (!ec) self->on_queue_timeout(ticket);
  });
}

void Session::on_queue_timeout(WorkQueue::Ticket ticket) {
  // A worker may have taken the request just now: then its answer is on the way.
  if (phase_ != Phase::handling || queued_ != ticket || !shared_.work_lane.withdraw(ticket)) return;
  queued_.reset();
  answer_busy("all " + std::to_string(shared_.work_lane.threads()) +
              " workers were taken for the queue timeout of " +
              std::to_string(shared_.config.queue_timeout.count()) + " ms");
}

void Session::answer_busy(const std::string& detail) {
  // The request was read whole, so the connection can go on: the client may retry on it.
  Response response =
      shared_.error_response(ErrorCode::busy, detail + "; nothing was done: try again later",
                             request_->version(), request_->keep_alive());
  response.set(bhttp::field::retry_after, retry_after(shared_.config.queue_timeout));
  send(std::move(response), true);
}

Response Session::call_handler(const Request& request) const {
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

void Session::answer_error(ErrorCode code, std::string_view detail, bool keep_alive) {
  request_ = std::make_shared<Request>(parser_ ? parser_->release() : Request{});
  parser_.reset();
  send(shared_.error_response(code, detail, request_->version(), keep_alive), keep_alive);
}

void Session::send(Response response, bool may_keep_alive) {
  if (phase_ == Phase::closed) return;  // the drain time ran out while the handler ran
  phase_ = Phase::writing;
  queued_.reset();
  queue_timer_.cancel();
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

void Session::on_write(error_code ec) {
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

void Session::linger_close() {
  phase_ = Phase::lingering;
  error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return close_now();
  stream_.expires_after(shared_.config.linger_timeout);
  discard_input();
}

void Session::discard_input() {
  buffer_.clear();
  stream_.async_read_some(buffer_.prepare(kReadChunk),
                          [self = shared_from_this()](error_code ec, std::size_t) {
                            if (ec) return self->close_now();
                            self->discard_input();
                          });
}

void Session::close_now() {
  if (phase_ == Phase::closed) return;
  phase_ = Phase::closed;
  // A request still waiting for a worker is not worth running for nobody.
  if (queued_) shared_.work_lane.withdraw(*queued_);
  queued_.reset();
  queue_timer_.cancel();
  error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.close();
  if (shared_.connections.close(this) && shared_.stopping) shared_.on_drained();
}

}  // namespace sunroute::http::detail
