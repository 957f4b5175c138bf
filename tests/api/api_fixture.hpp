#pragma once
// What the API tests share: the API over a temporary database seeded with the sample city (map
// 1), called without sockets, and the checks of its answers.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "server/api/api.hpp"
#include "server/db/database.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {

// Imports the sample city, partitions it and stores it in `database`; returns its map id.
std::int64_t insert_sample_city(db::Database& database);

// A request as a client sends it: HTTP/1.1, a Host, and the body (if any) with its Content-Type.
api::Request request_to(boost::beast::http::verb method, const std::string& target,
                        const std::string& body = "",
                        const std::string& content_type = "application/json");

// The body of an answer, parsed as JSON.
nlohmann::json body_of(const api::Response& response);

// A problem answer (RFC 9457): the status, its media type, CORS, the code, a title and a detail,
// and (if given) the pointer.
void require_problem(const api::Response& response, unsigned status, const std::string& code,
                     const std::string& pointer = "");

struct ApiFixture {
  TempDir dir;
  db::Database database{dir.path("api.db")};
  api::Api api{database, {}};
  std::int64_t city = 0;  // the sample city's map id (1)

  ApiFixture();
  api::Response call(boost::beast::http::verb method, const std::string& target,
                     const std::string& body = "",
                     const std::string& content_type = "application/json") const;
};

}  // namespace sunroute::test
