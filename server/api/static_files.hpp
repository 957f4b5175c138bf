#pragma once
// The browser page's files (web/static/, and Leaflet from where the system installed it) served
// read-only, as a pure function from request to response like the API: no sockets here. A URL
// path resolves inside one folder only (no "..", no hidden files, no symlink out of the folder,
// no directory listings); answers carry their Content-Type, an ETag and Last-Modified (a
// conditional GET answers 304) and "Cache-Control: no-cache", so a browser revalidates and picks
// up a new version at once. Everything else is problem+json, as in the rest of the API.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/api/problem.hpp"

namespace sunroute::api {

// One folder served under a URL prefix ("/web/" -> web/static).
struct StaticMount {
  std::string prefix;  // starts and ends with '/'
  std::filesystem::path root;
};

class StaticFiles {
 public:
  // `index` is the URL path answered at "/" (it must lie under a mount). The longest matching
  // prefix wins, so a mount may sit inside another's URL space.
  StaticFiles(std::vector<StaticMount> mounts, std::string index);

  // The page's layout: web_root at /web/ (its index.html at /) and, if given, Leaflet's folder
  // at /web/vendor/leaflet/.
  static StaticFiles page(const std::filesystem::path& web_root,
                          const std::filesystem::path& leaflet_root);

  // Whether the URL target is this handler's ("/" or under a mount), whatever the method.
  bool serves(std::string_view target) const;
  // The label for metrics: "/" or the mount's prefix with "*" ("/web/*"); "" when not ours.
  std::string route_of(std::string_view target) const;
  // GET and HEAD; 404 for anything that does not resolve to a regular file inside its mount,
  // 405 (Allow: GET, HEAD) for other methods. Never throws.
  Response operator()(const Request& request) const;

  // The file a URL path names, or nothing (not ours, unsafe, missing, not a regular file).
  std::optional<std::filesystem::path> resolve(std::string_view path) const;
  // The Content-Type for a file name, by its extension (application/octet-stream if unknown).
  static std::string_view content_type(const std::filesystem::path& file);

 private:
  const StaticMount* mount_of(std::string_view path) const;
  Response file_response(const Request& request, const std::filesystem::path& file) const;

  std::vector<StaticMount> mounts_;
  std::string index_;
};

}  // namespace sunroute::api
