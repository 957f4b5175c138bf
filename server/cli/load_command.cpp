// `sunroute load URL`: the HTTP load generator of scripts/load.sh (server/http/load_client.hpp),
// printing one JSON object: accepted requests per second, their p50 and p99, refusals (503),
// other answers, client time-outs and connection errors.
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"
#include "server/http/load_client.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

// http://HOST[:PORT][/PATH]: the only form a load run needs (no TLS, no user info).
void read_url(const std::string& url, http::LoadSpec& spec) {
  const std::string scheme = "http://";
  if (url.rfind(scheme, 0) != 0)
    fail(ErrorCode::invalid_argument, "the URL must start with http://, not \"" + url + "\"",
         "URL");
  const std::string rest = url.substr(scheme.size());
  const std::size_t slash = rest.find('/');
  const std::string authority = rest.substr(0, slash);
  spec.target = slash == std::string::npos ? "/" : rest.substr(slash);
  const std::size_t colon = authority.rfind(':');
  spec.host = authority.substr(0, colon);
  if (spec.host.empty()) fail(ErrorCode::invalid_argument, "the URL has no host", "URL");
  if (colon == std::string::npos) {
    spec.port = 80;
    return;
  }
  const std::string port = authority.substr(colon + 1);
  std::size_t used = 0;
  unsigned long value = 0;
  try {
    value = std::stoul(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port.size() || port.empty() || value == 0 || value > 65535)
    fail(ErrorCode::invalid_argument, "the URL's port must be 1 to 65535, not \"" + port + "\"",
         "URL");
  spec.port = static_cast<std::uint16_t>(value);
}

std::chrono::milliseconds seconds_option(const po::variables_map& values, const char* name) {
  const double seconds = values[name].as<double>();
  if (!(seconds > 0 && seconds <= 86400))
    fail(ErrorCode::invalid_argument,
         std::string("--") + name + " must be more than 0 and at most 86400 seconds",
         "--" + std::string(name));
  return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000));
}

}  // namespace

int load_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "sunroute load URL: closed-loop HTTP load, latencies by answer (scripts/load.sh)");
  options.add_options()("help,h", "show this help")("url", po::value<std::string>(),
                                                    "http://HOST:PORT/PATH")(
      "method", po::value<std::string>()->default_value("GET"), "HTTP method")(
      "body", po::value<std::string>(), "file whose bytes are each request's body")(
      "content-type", po::value<std::string>()->default_value("application/json"),
      "the body's Content-Type")("connections,c", po::value<std::size_t>()->default_value(1),
                                 "persistent connections, each with one request in flight")(
      "seconds,d", po::value<double>()->default_value(10), "how long to run")(
      "timeout", po::value<double>()->default_value(2),
      "seconds after which a request without its answer is a client time-out");
  po::positional_options_description positional;
  positional.add("url", 1);
  return guarded(err, [&]() -> int {
    const po::variables_map values = parse_options(args, options, positional);
    if (values.count("help")) {
      out << options;
      return 0;
    }
    if (!values.count("url")) fail(ErrorCode::invalid_argument, "a URL is required", "URL");
    http::LoadSpec spec;
    read_url(values["url"].as<std::string>(), spec);
    spec.method = values["method"].as<std::string>();
    spec.content_type = values["content-type"].as<std::string>();
    if (values.count("body")) {
      const std::string file = values["body"].as<std::string>();
      std::ifstream in(file, std::ios::binary);
      if (!in) fail(ErrorCode::io_error, "cannot open body file \"" + file + "\"", "--body");
      std::ostringstream bytes;
      bytes << in.rdbuf();
      spec.body = bytes.str();
    }
    spec.connections = values["connections"].as<std::size_t>();
    if (spec.connections < 1 || spec.connections > 10000)
      fail(ErrorCode::invalid_argument, "--connections must be 1 to 10000", "--connections");
    spec.duration = seconds_option(values, "seconds");
    spec.timeout = seconds_option(values, "timeout");
    const http::LoadResult result = http::run_load(spec);
    using http::LoadResult;
    const nlohmann::json report = {
        {"connections", spec.connections},
        {"seconds", result.seconds},
        {"accepted", result.accepted_ms.size()},
        {"accepted_per_second", result.accepted_per_second()},
        {"accepted_p50_ms", LoadResult::percentile(result.accepted_ms, 50)},
        {"accepted_p99_ms", LoadResult::percentile(result.accepted_ms, 99)},
        {"refused", result.refused_ms.size()},
        {"refused_p99_ms", LoadResult::percentile(result.refused_ms, 99)},
        {"other_status", result.other_status},
        {"timeouts", result.timeouts},
        {"connection_errors", result.connection_errors}};
    out << report.dump() << "\n";
    return 0;
  });
}

}  // namespace sunroute::cli
