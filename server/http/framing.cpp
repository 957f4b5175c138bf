#include "server/http/framing.hpp"

#include <boost/beast/core/string.hpp>
#include <boost/beast/http/rfc7230.hpp>

#include <cstddef>

namespace sunroute::http::detail {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;

// Framing that Beast 1.74 accepts but that lets a proxy in front of the server and the server
// disagree on where a request ends (request smuggling, RFC 9112 section 11.2). Beast itself
// already refuses different Content-Length values and a chunked Transfer-Encoding with a
// Content-Length; it treats any other Transfer-Encoding as "no body".
std::optional<std::string_view> framing_problem(const bhttp::request_header<>& header) {
  std::size_t content_lengths = 0;
  std::size_t transfer_encodings = 0;
  std::size_t hosts = 0;
  bool content_length_is_list = false;
  beast::string_view transfer_encoding;
  for (const auto& field : header) {
    if (field.name() == bhttp::field::content_length) {
      ++content_lengths;
      content_length_is_list =
          content_length_is_list || field.value().find(',') != field.value().npos;
    } else if (field.name() == bhttp::field::transfer_encoding) {
      ++transfer_encodings;
      transfer_encoding = field.value();
    } else if (field.name() == bhttp::field::host) {
      ++hosts;
    }
  }
  // RFC 9112 section 3.2: an HTTP/1.1 request has exactly one Host (HTTP/1.0 may have none).
  if (hosts > 1) return "more than one Host";
  if (hosts == 0 && header.version() >= 11) return "no Host in an HTTP/1.1 request";
  if (content_lengths > 1 || content_length_is_list) return "more than one Content-Length";
  if (transfer_encodings == 0) return std::nullopt;
  if (transfer_encodings > 1) return "more than one Transfer-Encoding";
  if (content_lengths == 1) return "both Transfer-Encoding and Content-Length";
  // The parser trims the value; coding names are case-insensitive (RFC 9112 section 7).
  if (!beast::iequals(transfer_encoding, "chunked"))
    return "a Transfer-Encoding other than chunked";
  if (header.version() < 11) return "Transfer-Encoding in an HTTP/1.0 request";
  return std::nullopt;
}

bool expects_continue(const bhttp::request_header<>& header) {
  return header.version() >= 11 && beast::iequals(header[bhttp::field::expect], "100-continue");
}

bool asks_to_close(const Response& response) {
  return bhttp::token_list{response[bhttp::field::connection]}.exists("close");
}

void frame(Response& response, bool head_request) {
  const unsigned status = response.result_int();
  if (status / 100 == 1 || status == 204 || status == 304) {
    // These never have a body (RFC 9110 section 6.4.1); a 304's Content-Length, if the handler
    // set one, describes the representation and may stay.
    response.body().clear();
    response.erase(bhttp::field::transfer_encoding);
    if (status != 304) response.erase(bhttp::field::content_length);
    return;
  }
  // A HEAD answer may state the size of what GET would send; only its header is written.
  if (head_request && response.has_content_length()) return;
  response.prepare_payload();
}

}  // namespace sunroute::http::detail
