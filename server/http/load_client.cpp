#include "server/http/load_client.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.hpp"

namespace sunroute::http {

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

// What every connection shares: the run's deadline and its tallies (one thread: no locks).
struct Run {
  const LoadSpec& spec;
  tcp::resolver::results_type endpoints;
  Clock::time_point deadline;
  LoadResult result;
  bool over = false;
};

// One connection's loop: connect, then request and answer until the run is over. After an error
// or a time-out it waits a little and connects again, so that a refusing server is not spun on.
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(net::io_context& ioc, Run& run)
      : run_(run), stream_(ioc), pause_(ioc), request_(make_request(run.spec)) {}

  void connect() {
    if (run_.over) return;
    stream_.expires_at(std::min(run_.deadline, Clock::now() + run_.spec.timeout));
    stream_.async_connect(run_.endpoints,
                          [self = shared_from_this()](beast::error_code ec, const auto&) {
                            if (ec) return self->failed(ec, false);
                            self->send();
                          });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
    pause_.cancel();
  }

 private:
  static bhttp::request<bhttp::string_body> make_request(const LoadSpec& spec) {
    bhttp::request<bhttp::string_body> request{bhttp::string_to_verb(spec.method), spec.target, 11};
    request.set(bhttp::field::host, spec.host + ":" + std::to_string(spec.port));
    request.set(bhttp::field::user_agent, "sunroute-load");
    if (!spec.body.empty()) {
      request.set(bhttp::field::content_type, spec.content_type);
      request.body() = spec.body;
    }
    request.keep_alive(true);
    request.prepare_payload();
    return request;
  }

  void send() {
    if (run_.over) return;
    response_ = {};
    sent_ = Clock::now();
    // One deadline for the write and the read: the request's whole round trip.
    stream_.expires_after(run_.spec.timeout);
    bhttp::async_write(stream_, request_, [self = shared_from_this()](beast::error_code ec, auto) {
      if (ec) return self->failed(ec, true);
      bhttp::async_read(self->stream_, self->buffer_, self->response_,
                        [self](beast::error_code read_ec, auto) {
                          if (read_ec) return self->failed(read_ec, true);
                          self->answered();
                        });
    });
  }

  void answered() {
    if (run_.over) return;  // arrived after the end: not part of the run
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent_).count();
    const unsigned status = response_.result_int();
    if (status >= 200 && status < 300)
      run_.result.accepted_ms.push_back(ms);
    else if (status == 503)
      run_.result.refused_ms.push_back(ms);
    else
      ++run_.result.other_status;
    if (!response_.keep_alive()) return reconnect();
    send();
  }

  void failed(beast::error_code ec, bool in_request) {
    if (run_.over) return;
    if (ec == beast::error::timeout && in_request)
      ++run_.result.timeouts;
    else
      ++run_.result.connection_errors;
    reconnect(std::chrono::milliseconds(10));
  }

  void reconnect(std::chrono::milliseconds pause = std::chrono::milliseconds(0)) {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
    buffer_.clear();
    pause_.expires_after(pause);
    pause_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->connect();
    });
  }

  Run& run_;
  beast::tcp_stream stream_;
  net::steady_timer pause_;
  beast::flat_buffer buffer_;
  bhttp::request<bhttp::string_body> request_;
  bhttp::response<bhttp::string_body> response_;
  Clock::time_point sent_;
};

}  // namespace

double LoadResult::accepted_per_second() const {
  return seconds > 0 ? static_cast<double>(accepted_ms.size()) / seconds : 0.0;
}

double LoadResult::percentile(const std::vector<double>& sorted_ms, double p) {
  if (sorted_ms.empty()) return 0.0;
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted_ms.size()));
  const auto index = static_cast<std::size_t>(std::clamp(rank, 1.0, 1.0 * sorted_ms.size())) - 1;
  return sorted_ms[index];
}

LoadResult run_load(const LoadSpec& spec) {
  if (bhttp::string_to_verb(spec.method) == bhttp::verb::unknown)
    fail(ErrorCode::invalid_argument, "unknown HTTP method \"" + spec.method + "\"", "--method");
  net::io_context ioc;
  beast::error_code ec;
  tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(spec.host, std::to_string(spec.port), ec);
  if (ec)
    fail(ErrorCode::invalid_argument, "cannot resolve \"" + spec.host + "\": " + ec.message(),
         "URL");

  const Clock::time_point started = Clock::now();
  Run run{spec, endpoints, started + spec.duration, {}, false};
  std::vector<std::shared_ptr<Connection>> connections;
  for (std::size_t i = 0; i < spec.connections; ++i) {
    connections.push_back(std::make_shared<Connection>(ioc, run));
    connections.back()->connect();
  }
  net::steady_timer end(ioc);
  end.expires_at(run.deadline);
  end.async_wait([&](beast::error_code) {
    run.over = true;
    for (const auto& connection : connections)
      connection->close();
  });
  ioc.run();

  LoadResult result = std::move(run.result);
  result.seconds = std::chrono::duration<double>(spec.duration).count();
  std::sort(result.accepted_ms.begin(), result.accepted_ms.end());
  std::sort(result.refused_ms.begin(), result.refused_ms.end());
  return result;
}

}  // namespace sunroute::http
