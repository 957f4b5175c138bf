#pragma once
// What the transport checks and sets in an HTTP/1.1 message's framing (internal to server/http):
// where a request's body ends, what a response's header says of its body.
#include <boost/beast/http/message.hpp>

#include <optional>
#include <string_view>

#include "server/http/server.hpp"

namespace sunroute::http::detail {

// The interim answer to "Expect: 100-continue".
inline constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";

// Framing that Beast 1.74 accepts but that lets a proxy in front of the server and the server
// disagree on where a request ends (request smuggling, RFC 9112 section 11.2); nothing when the
// framing is fine.
std::optional<std::string_view> framing_problem(const boost::beast::http::request_header<>& header);

// An HTTP/1.1 request that waits for 100 Continue before it sends its body.
bool expects_continue(const boost::beast::http::request_header<>& header);

// The response says "Connection: close".
bool asks_to_close(const Response& response);

// Makes the header describe the body that will be written: Beast writes a string_body as it is.
void frame(Response& response, bool head_request);

}  // namespace sunroute::http::detail
