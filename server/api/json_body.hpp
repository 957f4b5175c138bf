#pragma once
// A request's JSON body, for every endpoint that takes one.
#include <nlohmann/json.hpp>

#include "server/api/router.hpp"

namespace sunroute::api {

// The body parsed as JSON. It must say it is JSON (application/json or any +json type, such as
// application/geo+json): a browser sends text/plain or form bodies from any page without a CORS
// preflight, so accepting them would let any web page write here (415 otherwise). Not JSON:
// Error(invalid_json), 400.
nlohmann::json json_body(const Call& call);

}  // namespace sunroute::api
