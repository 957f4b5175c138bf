#include "tests/http/test_client.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>

#include <array>
#include <exception>
#include <limits>
#include <stdexcept>

namespace sunroute::test {

using namespace http;

namespace net = boost::asio;
namespace bhttp = boost::beast::http;
using boost::system::error_code;

Config test_config() {
  Config config;
  config.address = "127.0.0.1";
  config.port = 0;
  config.io_threads = 1;
  config.worker_threads = 2;
  config.request_timeout = 2s;
  config.keep_alive_timeout = 2s;
  config.write_timeout = 2s;
  config.linger_timeout = 500ms;
  config.drain_timeout = 2s;
  return config;
}

std::string to_string(boost::beast::string_view text) {
  return {text.data(), text.size()};
}

Response text_response(unsigned status, std::string body, unsigned version) {
  Response response{static_cast<bhttp::status>(status), version};
  response.set(bhttp::field::content_type, "text/plain");
  response.body() = std::move(body);
  return response;
}

Response echo(const Request& request) {
  return text_response(
      200,
      to_string(request.method_string()) + " " + to_string(request.target()) + " " + request.body(),
      request.version());
}

RunningServer::RunningServer(Config config, Handler handler, Hooks hooks)
    : server_(std::move(config), std::move(handler), std::move(hooks)),
      stopped_future_(stopped_.get_future()),
      thread_([this] {
        try {
          server_.run();
          stopped_.set_value();
        } catch (...) {
          stopped_.set_exception(std::current_exception());
        }
      }) {}

RunningServer::~RunningServer() {
  server_.stop();
  thread_.join();
}

bool RunningServer::wait_until_stopped(std::chrono::milliseconds limit) {
  if (stopped_future_.wait_for(limit) != std::future_status::ready) return false;
  stopped_future_.get();  // rethrows what run() threw
  return true;
}

Client::Client() : socket_(ioc_) {
  socket_.open(net::ip::tcp::v4());
}

Client::Client(std::uint16_t port) : Client() {
  connect(port);
}

void Client::connect(std::uint16_t port) {
  socket_.connect({net::ip::make_address("127.0.0.1"), port});
}

template <class Start>
error_code Client::await(Start start, std::chrono::milliseconds limit) {
  std::optional<error_code> result;
  start([&result](error_code ec, std::size_t) { result = ec; });
  ioc_.restart();
  ioc_.run_for(limit);
  if (result) return *result;
  socket_.cancel();
  ioc_.restart();
  ioc_.run();  // lets the cancelled operation finish before `result` goes
  return net::error::timed_out;
}

void Client::send(std::string_view bytes) {
  net::write(socket_, net::buffer(bytes));
}

Response Client::read_response(bool head) {
  bhttp::response_parser<bhttp::string_body> parser;
  // Beast 1.74 misreads boost::none as "no body allowed"; the largest number means no limit.
  parser.body_limit(std::numeric_limits<std::uint64_t>::max());
  parser.skip(head);
  const error_code ec = await(
      [&](auto done) { bhttp::async_read(socket_, buffer_, parser, std::move(done)); }, kPatience);
  if (ec) throw std::runtime_error("no response: " + ec.message());
  return parser.release();
}

Closing Client::wait_for_close() {
  Closing closing;
  closing.received.assign(static_cast<const char*>(buffer_.data().data()), buffer_.size());
  buffer_.clear();
  std::array<char, 4096> scratch;
  for (;;) {
    std::size_t got = 0;
    const error_code ec = await(
        [&](auto done) {
          socket_.async_read_some(net::buffer(scratch),
                                  [&got, done](error_code read_error, std::size_t bytes) mutable {
                                    got = bytes;
                                    done(read_error, bytes);
                                  });
        },
        kPatience);
    closing.received.append(scratch.data(), got);
    if (!ec) continue;
    closing.closed = ec == net::error::eof || ec == net::error::connection_reset;
    return closing;
  }
}

std::optional<std::size_t> Client::drip(std::string_view bytes, std::chrono::milliseconds gap,
                                        std::string& received) {
  std::array<char, 4096> scratch;
  bool server_closed = false;
  // One read stays pending while the bytes go out: it ends when the server closes.
  socket_.async_read_some(net::buffer(scratch), [&](error_code ec, std::size_t got) {
    received.append(scratch.data(), got);
    server_closed = ec != net::error::operation_aborted;
  });
  const auto finish = [&] {
    socket_.cancel();
    ioc_.restart();
    ioc_.run();
  };
  for (std::size_t sent = 0; sent < bytes.size(); ++sent) {
    ioc_.restart();
    ioc_.run_for(gap);
    if (server_closed) return sent;
    error_code ec;
    net::write(socket_, net::buffer(bytes.substr(sent, 1)), ec);
    if (ec) {
      finish();
      return sent;
    }
  }
  finish();
  if (server_closed) return bytes.size();
  return std::nullopt;
}

void Client::close() {
  error_code ignored;
  socket_.shutdown(net::ip::tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
}

std::string request_text(std::string_view method, std::string_view target, std::string_view fields,
                         std::string_view body, std::string_view version) {
  std::string text;
  text.append(method).append(" ").append(target).append(" ").append(version).append("\r\n");
  text.append("Host: test\r\n").append(fields);
  if (!body.empty()) text.append("Content-Length: ").append(std::to_string(body.size())) += "\r\n";
  text.append("\r\n").append(body);
  return text;
}

void Gate::open() {
  std::lock_guard lock(mutex_);
  open_ = true;
  changed_.notify_all();
}

void Gate::pass() {
  std::unique_lock lock(mutex_);
  ++arrivals_;
  changed_.notify_all();
  changed_.wait_for(lock, kPatience * 2, [this] { return open_; });
}

bool Gate::wait_for_arrivals(std::size_t count) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, kPatience, [&] { return arrivals_ >= count; });
}

void Recorder::add(std::string line) {
  std::lock_guard lock(mutex_);
  lines_.push_back(std::move(line));
  changed_.notify_all();
}

std::vector<std::string> Recorder::wait_for(std::size_t count) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, kPatience, [&] { return lines_.size() >= count; });
  return lines_;
}

std::vector<std::string> Recorder::lines() {
  std::lock_guard lock(mutex_);
  return lines_;
}

}  // namespace sunroute::test
