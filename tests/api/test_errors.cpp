// The one error table (core/error.hpp): each code has its row, and each row is what the API and
// the command line answer for it.
#include <catch2/catch.hpp>

#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "server/api/problem.hpp"
#include "server/io/instance_json.hpp"

namespace sunroute::test {
namespace {

namespace http = boost::beast::http;

TEST_CASE("every code has its own row of the error table", "[errors]") {
  for (std::size_t i = 0; i < kErrorTable.size(); ++i) {
    const ErrorInfo& row = kErrorTable[i];
    CAPTURE(row.name);
    CHECK(static_cast<std::size_t>(row.code) == i);
    CHECK(&error_info(row.code) == &row);
    // The title is the status phrase (type about:blank, RFC 9457 section 4.2.1).
    CHECK(row.title ==
          api::to_std(http::obsolete_reason(static_cast<http::status>(row.http_status))));
    CHECK((row.exit_status == 1 || row.exit_status == 2 || row.exit_status == 3));
    CHECK((row.http_status >= 500) == (row.exit_status == 1));
  }
  CHECK(kErrorTable.back().code == ErrorCode::internal);
}

TEST_CASE("the API and the command line answer an error from its row", "[errors]") {
  const Error error(ErrorCode::unknown_place, "no landing place \"P9\"", "/to");
  const api::Response response = api::problem_response(error, 11, true);
  CHECK(response.result_int() == 404);
  CHECK(response[http::field::content_type] == "application/problem+json");
  const auto body = nlohmann::json::parse(response.body());
  CHECK(body == nlohmann::json{{"type", "about:blank"},
                               {"title", "Not Found"},
                               {"status", 404},
                               {"detail", "no landing place \"P9\""},
                               {"code", "NotFound"},
                               {"pointer", "/to"}});
  const auto line = io::write_error(error);
  CHECK(line == nlohmann::json{{"code", "unknown_place"},
                               {"message", "no landing place \"P9\""},
                               {"pointer", "/to"}});
  // No pointer, no member.
  const auto whole = nlohmann::json::parse(
      api::problem_response(Error(ErrorCode::too_big, "too many places"), 11, false).body());
  CHECK(!whole.contains("pointer"));
  CHECK(whole.at("code") == "TooBig");
  CHECK(whole.at("status") == 413);
}

}  // namespace
}  // namespace sunroute::test
