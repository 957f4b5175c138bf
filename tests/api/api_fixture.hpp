#pragma once
// The API over a temporary database seeded with the sample city (map 1), called without
// sockets: what the API tests share.
#include <string>

#include "server/api/api.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {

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
