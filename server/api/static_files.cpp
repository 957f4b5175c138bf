#include "server/api/static_files.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "geo/text.hpp"

namespace sunroute::api {
namespace {

namespace fs = std::filesystem;

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The URL path percent-decoded, or nothing for a malformed escape. Decoding comes before the
// checks below, so "%2e%2e" and "%2f" cannot smuggle a ".." or a separator past them.
std::optional<std::string> decode_path(std::string_view path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] != '%') {
      out += path[i];
      continue;
    }
    if (i + 2 >= path.size() || hex(path[i + 1]) < 0 || hex(path[i + 2]) < 0) return std::nullopt;
    out += static_cast<char>(hex(path[i + 1]) * 16 + hex(path[i + 2]));
    i += 2;
  }
  return out;
}

std::string_view path_of(std::string_view target) {
  return target.substr(0, target.find_first_of("?#"));
}

// Whether `inner` is `outer` or lies below it (both canonical): compared by components, so
// "/srv/web2" is not inside "/srv/web".
bool inside(const fs::path& inner, const fs::path& outer) {
  return std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end()).first == outer.end();
}

std::string http_date(std::time_t seconds) {
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  std::array<char, 64> text{};
  // strftime's %a and %b are the C locale's unless the program changes it; sunroute never does.
  const std::size_t size =
      std::strftime(text.data(), text.size(), "%a, %d %b %Y %H:%M:%S GMT", &utc);
  return {text.data(), size};
}

std::optional<std::time_t> parse_http_date(std::string_view text) {
  std::tm utc{};
  const std::string copy(text);
  const char* end = strptime(copy.c_str(), "%a, %d %b %Y %H:%M:%S GMT", &utc);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return timegm(&utc);
}

std::time_t modified_seconds(const fs::path& file, std::error_code& error) {
  const auto time = fs::last_write_time(file, error);
  if (error) return 0;
  const auto system = std::chrono::file_clock::to_sys(time);
  return std::chrono::system_clock::to_time_t(
      std::chrono::time_point_cast<std::chrono::system_clock::duration>(system));
}

// An entity tag that changes whenever the file's size or modification time does.
std::string entity_tag(std::uintmax_t size, const fs::path& file, std::error_code& error) {
  const auto time = fs::last_write_time(file, error);
  std::ostringstream tag;
  tag << '"' << std::hex << size << '-' << time.time_since_epoch().count() << '"';
  return tag.str();
}

// If-None-Match: "*" or a list of tags (weak ones compare by their opaque part, RFC 9110 13.1.2).
bool matches_tag(std::string_view header, std::string_view tag) {
  std::size_t start = 0;
  while (start < header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    std::string_view item = header.substr(start, comma - start);
    item.remove_prefix(std::min(item.find_first_not_of(' '), item.size()));
    item.remove_suffix(item.size() - std::min(item.find_last_not_of(' ') + 1, item.size()));
    if (item.rfind("W/", 0) == 0) item.remove_prefix(2);
    if (item == "*" || item == tag) return true;
    start = comma + 1;
  }
  return false;
}

Response not_found(const Request& request, std::string_view path) {
  return problem_response(Error(ErrorCode::not_found, "no resource at " + std::string(path)),
                          request.version(), request.keep_alive());
}

}  // namespace

StaticFiles::StaticFiles(std::vector<StaticMount> mounts, std::string index)
    : mounts_(std::move(mounts)), index_(std::move(index)) {
  // Longest prefix first, so that the first match is the most specific.
  std::stable_sort(mounts_.begin(), mounts_.end(),
                   [](const auto& a, const auto& b) { return a.prefix.size() > b.prefix.size(); });
}

StaticFiles StaticFiles::page(const fs::path& web_root, const fs::path& leaflet_root) {
  std::vector<StaticMount> mounts{{"/web/", web_root}};
  if (!leaflet_root.empty()) mounts.push_back({"/web/vendor/leaflet/", leaflet_root});
  return StaticFiles(std::move(mounts), "/web/index.html");
}

const StaticMount* StaticFiles::mount_of(std::string_view path) const {
  for (const StaticMount& mount : mounts_)
    if (path.substr(0, mount.prefix.size()) == mount.prefix) return &mount;
  return nullptr;
}

bool StaticFiles::serves(std::string_view target) const {
  const std::string_view path = path_of(target);
  return path == "/" || mount_of(path) != nullptr;
}

std::string StaticFiles::route_of(std::string_view target) const {
  const std::string_view path = path_of(target);
  if (path == "/") return "/";
  const StaticMount* mount = mount_of(path);
  return mount ? mount->prefix + "*" : "";
}

std::optional<fs::path> StaticFiles::resolve(std::string_view target) const {
  std::string_view raw = path_of(target);
  if (raw == "/") raw = index_;
  const auto path = decode_path(raw);
  if (!path || path->find('\0') != std::string::npos || path->find('\\') != std::string::npos)
    return std::nullopt;
  const StaticMount* mount = mount_of(*path);
  if (mount == nullptr || mount->root.empty()) return std::nullopt;
  // Every segment a plain name: no "", ".", ".." and no hidden files (".git", ".env").
  fs::path relative;
  std::string_view rest = std::string_view(*path).substr(mount->prefix.size());
  if (rest.empty()) return std::nullopt;  // the folder itself: no listings
  while (true) {
    const std::size_t slash = std::min(rest.find('/'), rest.size());
    const std::string_view segment = rest.substr(0, slash);
    if (segment.empty() || segment.front() == '.') return std::nullopt;
    relative /= std::string(segment);
    if (slash == rest.size()) break;
    rest.remove_prefix(slash + 1);
  }
  // Symlinks are followed, but what they lead to must still be inside the mount's folder.
  std::error_code error;
  const fs::path root = fs::canonical(mount->root, error);
  if (error) return std::nullopt;
  const fs::path file = fs::canonical(root / relative, error);
  if (error || !inside(file, root) || !fs::is_regular_file(file, error) || error)
    return std::nullopt;
  return file;
}

std::string_view StaticFiles::content_type(const fs::path& file) {
  static const std::array<std::pair<std::string_view, std::string_view>, 17> types{{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".geojson", "application/geo+json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".webp", "image/webp"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/markdown; charset=utf-8"},
  }};
  const std::string extension = geo::lower(file.extension().string());
  for (const auto& [ending, type] : types)
    if (extension == ending) return type;
  return "application/octet-stream";
}

Response StaticFiles::operator()(const Request& request) const {
  const std::string_view target = to_std(request.target());
  const std::string path(path_of(target));
  try {
    if (request.method() == http::verb::options) {  // what may be done here (RFC 9110 9.3.7)
      Response response{http::status::no_content, request.version()};
      response.keep_alive(request.keep_alive());
      response.set(http::field::allow, "GET, HEAD, OPTIONS");
      return response;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      Response response =
          problem_response(Error(ErrorCode::method_not_allowed,
                                 std::string(request.method_string()) + " is not allowed on " +
                                     path + " (allowed: GET, HEAD, OPTIONS)"),
                           request.version(), request.keep_alive());
      response.set(http::field::allow, "GET, HEAD, OPTIONS");
      return response;
    }
    const auto file = resolve(target);
    if (!file) return not_found(request, path);
    return file_response(request, *file);
  } catch (const std::exception&) {  // a file that vanished or cannot be read: as if missing
    return not_found(request, path);
  }
}

Response StaticFiles::file_response(const Request& request, const fs::path& file) const {
  std::error_code error;
  const std::uintmax_t size = fs::file_size(file, error);
  const std::string tag = error ? "" : entity_tag(size, file, error);
  const std::time_t modified = error ? 0 : modified_seconds(file, error);
  if (error) return not_found(request, path_of(to_std(request.target())));

  Response response{http::status::ok, request.version()};
  response.keep_alive(request.keep_alive());
  response.set(http::field::etag, tag);
  response.set(http::field::last_modified, http_date(modified));
  response.set(http::field::cache_control, "no-cache");
  response.set("X-Content-Type-Options", "nosniff");
  // If-None-Match decides when present; If-Modified-Since only without it (RFC 9110 13.2.2).
  const auto none_match = request.find(http::field::if_none_match);
  const auto since = request.find(http::field::if_modified_since);
  bool fresh = false;
  if (none_match != request.end()) {
    fresh = matches_tag(to_std(none_match->value()), tag);
  } else if (since != request.end()) {
    const auto when = parse_http_date(to_std(since->value()));
    fresh = when && modified <= *when;
  }
  if (fresh) {
    response.result(http::status::not_modified);
    return response;
  }

  std::ifstream in(file, std::ios::binary);
  std::string body{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in && !in.eof()) return not_found(request, path_of(to_std(request.target())));
  const std::string_view type = content_type(file);
  response.set(http::field::content_type, to_beast(type));
  if (type.rfind("text/html", 0) == 0) {
    // The page talks to this server only; map tiles, if the user sets a tile URL, come from
    // anywhere as images. No inline scripts, no framing by other sites.
    response.set("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' data: blob: http: https:; "
                 "style-src 'self' 'unsafe-inline'; connect-src 'self'; object-src 'none'; "
                 "base-uri 'none'; frame-ancestors 'none'");
  }
  response.body() = std::move(body);
  response.prepare_payload();
  // HEAD: the same header, Content-Length included, without the body (the transport writes
  // only the header of a HEAD answer that states its length).
  if (request.method() == http::verb::head) response.body().clear();
  return response;
}

}  // namespace sunroute::api
