#pragma once
// A closed-loop HTTP/1.1 load generator (`sunroute load`, scripts/load.sh): N persistent
// connections, each sending the same request again as soon as the previous answer arrived, for a
// fixed time. Unlike wrk it ties each latency to its answer's status, so that accepted requests
// (2xx), refusals (503: the server shedding load) and client time-outs are counted and timed
// apart. One thread runs every connection (Asio), so it takes one core of the machine.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sunroute::http {

struct LoadSpec {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  std::string method = "GET";
  std::string target = "/";
  std::string body;  // sent with Content-Type `content_type` when not empty
  std::string content_type = "application/json";
  std::size_t connections = 1;
  std::chrono::milliseconds duration = std::chrono::seconds(10);
  // A request without its whole answer this long after it was sent is a client time-out: the
  // connection is closed and opened again (as wrk does, 2 s by default).
  std::chrono::milliseconds timeout = std::chrono::seconds(2);
};

struct LoadResult {
  double seconds = 0;                 // how long the run lasted
  std::vector<double> accepted_ms;    // latency of each 2xx answer, sorted
  std::vector<double> refused_ms;     // of each 503 answer, sorted
  std::size_t other_status = 0;       // answers neither 2xx nor 503
  std::size_t timeouts = 0;           // requests given up after LoadSpec::timeout
  std::size_t connection_errors = 0;  // failed connects, resets, closes before an answer

  double accepted_per_second() const;
  // The p-th percentile (0-100) of sorted latencies, nearest rank; 0 when there are none.
  static double percentile(const std::vector<double>& sorted_ms, double p);
};

// Runs the load on the calling thread. An unknown method or a host that does not resolve is an
// Error(invalid_argument).
LoadResult run_load(const LoadSpec& spec);

}  // namespace sunroute::http
