#include "server/api/json_body.hpp"

#include "geo/text.hpp"
#include "server/io/instance_json.hpp"

namespace sunroute::api {

nlohmann::json json_body(const Call& call) {
  std::string type(to_std(call.request[http::field::content_type]));
  type = geo::lower(type.substr(0, type.find(';')));
  const bool is_json = type == "application/json" ||
                       (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0);
  if (!is_json)
    fail(ErrorCode::unsupported_media_type,
         "send the body as Content-Type: application/json (got \"" + type + "\")");
  return io::parse_json(call.request.body());
}

}  // namespace sunroute::api
