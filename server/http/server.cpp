#include "server/http/server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/status.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "server/http/session.hpp"

namespace sunroute::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using beast::error_code;
using detail::Session;
using detail::Shared;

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

// The handler, counting the calls that are running (so that the drain knows what it waits for).
Handler counted(Handler handler, std::shared_ptr<std::atomic<std::size_t>> running) {
  return [handler = std::move(handler), running = std::move(running)](const Request& request) {
    struct Count {
      std::atomic<std::size_t>& running;
      explicit Count(std::atomic<std::size_t>& r) : running(r) { ++running; }
      ~Count() { --running; }
    } count(*running);
    return handler(request);
  };
}

// The listener. Its own work (accepting, backing off, signals, the drain deadline) runs on
// `strand`; members after `shared` are destroyed before its io_context.
struct Server::Impl {
  Impl(Config config, Handler handler, Hooks hooks)
      : owned(std::make_unique<Shared>(std::move(config), counted(std::move(handler), running),
                                       std::move(hooks))),
        shared(*owned),
        strand(net::make_strand(shared.ioc)),
        acceptor(strand),
        backoff_timer(strand),
        drain_timer(strand),
        grace_timer(strand),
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

  // Handler calls still running cannot be joined (the worker pool's destructor would wait for
  // them for ever): the shared state is left alive for them.
  ~Impl() {
    if (abandoned > 0) static_cast<void>(owned.release());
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
      threads.emplace_back([this] { run_io(); });
    }
    run_io();
    for (std::thread& thread : threads)
      thread.join();
  }

  // One thread's share of the I/O loop, until the loop stops. An exception out of a handler
  // (Beast's parser throws std::length_error for a chunked trailer field over 64 KiB, before
  // any handler of ours sees the request) ends only the operation it came from: that session
  // is destroyed with it, which closes its connection, and the loop goes on. No error in one
  // connection ends the process.
  void run_io() {
    for (;;) {
      try {
        shared.ioc.run();
        return;
      } catch (const std::exception& error) {
        shared.log(std::string("a connection failed and was closed: ") + error.what());
      } catch (...) {
        shared.log("a connection failed and was closed");
      }
    }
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
      if (running->load() == 0) return;
      // A handler call still running keeps the io_context busy (its work guard): it is asked to
      // give up, and after the grace left behind, so that shutdown always ends.
      if (shared.hooks.cancel) {
        try {
          shared.hooks.cancel();
        } catch (const std::exception& error) {
          shared.log(std::string("the cancel hook failed: ") + error.what());
        } catch (...) {
          shared.log("the cancel hook failed");
        }
      }
      wait_for_handlers(std::chrono::steady_clock::now() + shared.config.cancel_grace);
    });
    for (const auto& session : sessions) {
      net::post(session->executor(), [session] { session->on_stopping(); });
    }
  }

  // After the drain time and the cancel: polls until the handler calls have returned (then the
  // io_context runs out of work and run() returns) or the grace is over (then they are left).
  void wait_for_handlers(std::chrono::steady_clock::time_point until) {
    const std::size_t left = running->load();
    if (left == 0) return;
    if (std::chrono::steady_clock::now() >= until) {
      abandoned = left;
      shared.log(std::to_string(left) + " handler call" + (left == 1 ? " was" : "s were") +
                 " still running after the drain time and the cancel: not waiting for them");
      shared.ioc.stop();
      return;
    }
    grace_timer.expires_after(std::chrono::milliseconds(10));
    grace_timer.async_wait([this, until](error_code ec) {
      if (!ec) wait_for_handlers(until);
    });
  }

  std::shared_ptr<std::atomic<std::size_t>> running =
      std::make_shared<std::atomic<std::size_t>>(0);  // handler calls under way
  std::atomic<std::size_t> abandoned{0};              // set before the io_context stops
  std::unique_ptr<Shared> owned;
  Shared& shared;
  net::strand<net::io_context::executor_type> strand;
  tcp::acceptor acceptor;
  net::steady_timer backoff_timer;
  net::steady_timer drain_timer;
  net::steady_timer grace_timer;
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

std::size_t Server::abandoned() const {
  return impl_->abandoned.load();
}

}  // namespace sunroute::http
