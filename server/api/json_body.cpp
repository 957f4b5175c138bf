#include "server/api/json_body.hpp"

#include <algorithm>

#include <boost/beast/core/string.hpp>
#include <boost/beast/http/rfc7230.hpp>

#include "geo/text.hpp"
#include "server/io/instance_json.hpp"

namespace sunroute::api {

nlohmann::json json_body(const Call& call) {
  const std::string field(to_std(call.request[http::field::content_type]));
  const std::size_t semicolon = std::min(field.find(';'), field.size());
  const std::string type = geo::lower(field.substr(0, semicolon));
  const bool is_json = type == "application/json" ||
                       (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0);
  if (!is_json)
    fail(ErrorCode::unsupported_media_type,
         "send the body as Content-Type: application/json (got \"" + type + "\")");
  // JSON is UTF-8 (RFC 8259 section 8.1): a body said to be in another charset would be read as
  // something it is not.
  const std::string params = field.substr(semicolon);
  for (const auto& param : http::param_list{to_beast(params)}) {
    if (!boost::beast::iequals(param.first, "charset")) continue;
    std::string charset = geo::lower(std::string(to_std(param.second)));
    if (charset.size() >= 2 && charset.front() == '"' && charset.back() == '"')
      charset = charset.substr(1, charset.size() - 2);
    if (charset != "utf-8")
      fail(ErrorCode::unsupported_media_type,
           "JSON is UTF-8: send it with charset=utf-8 or none (got charset=" + charset + ")");
  }
  return io::parse_json(call.request.body());
}

}  // namespace sunroute::api
