// The web page's files (server/api/static_files.hpp) called as a function: what resolves and
// what does not (traversal, hidden files, symlinks out, folders), Content-Types, HEAD,
// conditional GETs, and the page as the API serves it.
#include <catch2/catch.hpp>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "server/api/api.hpp"
#include "server/api/static_files.hpp"
#include "tests/api/api_fixture.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {
namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
using nlohmann::json;

// A web root and a separate "leaflet" folder, with a secret file beside them.
struct Site {
  TempDir dir;
  fs::path web = fs::path(dir.path("web"));
  fs::path leaflet = fs::path(dir.path("leaflet"));
  api::StaticFiles files = make();

  api::StaticFiles make() {
    fs::create_directories(web / "js");
    fs::create_directories(web / "css");
    fs::create_directories(leaflet / "images");
    dir.file("web/index.html", "<!doctype html><title>sunroute</title>");
    dir.file("web/js/main.js", "export const x = 1;\n");
    dir.file("web/css/page.css", "body { margin: 0 }\n");
    dir.file("web/icon.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>");
    dir.file("web/data.bin", "\x01\x02");
    dir.file("web/.env", "SECRET=1");
    dir.file("leaflet/leaflet.js", "/* leaflet */");
    dir.file("leaflet/images/marker-icon.png", "\x89PNG");
    dir.file("secret.txt", "not for the web");
    return api::StaticFiles::page(web, leaflet);
  }

  api::Response call(http::verb method, const std::string& target,
                     const std::string& if_none_match = "",
                     const std::string& if_modified_since = "") const {
    api::Request request{method, target, 11};
    request.set(http::field::host, "test");
    if (!if_none_match.empty()) request.set(http::field::if_none_match, if_none_match);
    if (!if_modified_since.empty()) request.set(http::field::if_modified_since, if_modified_since);
    request.prepare_payload();
    return files(request);
  }
};

void require_not_found(const api::Response& response) {
  INFO(response.body());
  REQUIRE(response.result_int() == 404);
  CHECK(response[http::field::content_type] == "application/problem+json");
  const json problem = body_of(response);
  CHECK(problem["code"] == "NotFound");
  CHECK(problem["status"] == 404);
}

}  // namespace

TEST_CASE("static files: the page at /, its modules and Leaflet, with their Content-Types") {
  const Site site;
  const auto index = site.call(http::verb::get, "/");
  REQUIRE(index.result_int() == 200);
  CHECK(index.body() == "<!doctype html><title>sunroute</title>");
  CHECK(index[http::field::content_type] == "text/html; charset=utf-8");
  CHECK(index[http::field::cache_control] == "no-cache");
  CHECK(index["X-Content-Type-Options"] == "nosniff");
  CHECK_THAT(std::string(index["Content-Security-Policy"]), Catch::Contains("default-src 'self'"));
  CHECK(!index[http::field::etag].empty());
  CHECK_THAT(std::string(index[http::field::last_modified]), Catch::EndsWith(" GMT"));
  CHECK(site.call(http::verb::get, "/web/index.html").body() == index.body());

  const std::map<std::string, std::string> types{
      {"/web/js/main.js", "text/javascript; charset=utf-8"},
      {"/web/css/page.css", "text/css; charset=utf-8"},
      {"/web/icon.svg", "image/svg+xml"},
      {"/web/data.bin", "application/octet-stream"},
      {"/web/vendor/leaflet/leaflet.js", "text/javascript; charset=utf-8"},
      {"/web/vendor/leaflet/images/marker-icon.png", "image/png"},
      {"/web/js/main.js?v=2#top", "text/javascript; charset=utf-8"}};
  for (const auto& [target, type] : types) {
    INFO(target);
    const auto answer = site.call(http::verb::get, target);
    REQUIRE(answer.result_int() == 200);
    CHECK(answer[http::field::content_type] == type);
    CHECK(answer["Content-Security-Policy"].empty());  // the page's header only
  }
  CHECK(site.call(http::verb::get, "/web/vendor/leaflet/leaflet.js").body() == "/* leaflet */");
  CHECK(api::StaticFiles::content_type("A.HTML") == "text/html; charset=utf-8");
}

TEST_CASE("static files: nothing outside the folder, no hidden files, no listings") {
  const Site site;
  for (const std::string target :
       {"/web/../secret.txt", "/web/%2e%2e/secret.txt", "/web/js/..%2f..%2fsecret.txt",
        "/web/js/%2E%2E/%2E%2E/secret.txt", "/web/.env", "/web/%2eenv", "/web/", "/web/js",
        "/web/js/", "/web//index.html", "/web/./index.html", "/web/js\\main.js",
        "/web/js/main.js%00.png", "/web/%zz", "/web/missing.js", "/web/vendor/leaflet/",
        "/web/vendor/leaflet/../../secret.txt", "/web/vendor/leaflet/%2e%2e/web/index.html"}) {
    INFO(target);
    require_not_found(site.call(http::verb::get, target));
  }
  SECTION("a symlink out of the folder is refused, one inside it is followed") {
    fs::create_symlink(site.dir.path("secret.txt"), site.web / "out.txt");
    fs::create_directory_symlink(site.dir.path(""), site.web / "up");
    fs::create_symlink(site.web / "js" / "main.js", site.web / "alias.js");
    require_not_found(site.call(http::verb::get, "/web/out.txt"));
    require_not_found(site.call(http::verb::get, "/web/up/secret.txt"));
    const auto alias = site.call(http::verb::get, "/web/alias.js");
    REQUIRE(alias.result_int() == 200);
    CHECK(alias.body() == "export const x = 1;\n");
  }
  SECTION("a missing root serves nothing") {
    const api::StaticFiles none = api::StaticFiles::page(site.dir.path("nope"), "");
    api::Request request{http::verb::get, "/", 11};
    require_not_found(none(request));
    CHECK(none.serves("/web/vendor/leaflet/leaflet.js"));  // ours, and answered 404
    request.target("/web/vendor/leaflet/leaflet.js");
    require_not_found(none(request));
  }
}

TEST_CASE("static files: HEAD, conditional GET, other methods") {
  const Site site;
  const auto get = site.call(http::verb::get, "/web/js/main.js");
  const auto head = site.call(http::verb::head, "/web/js/main.js");
  REQUIRE(head.result_int() == 200);
  CHECK(head.body().empty());
  CHECK(head[http::field::content_length] == std::to_string(get.body().size()));
  CHECK(head[http::field::content_type] == get[http::field::content_type]);
  CHECK(head[http::field::etag] == get[http::field::etag]);
  require_not_found(site.call(http::verb::head, "/web/missing.js"));

  const std::string tag(get[http::field::etag]);
  const std::string modified(get[http::field::last_modified]);
  CHECK(site.call(http::verb::get, "/web/js/main.js", tag).result_int() == 304);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "\"other\", W/" + tag).result_int() == 304);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "*").result_int() == 304);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "\"other\"").result_int() == 200);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "", modified).result_int() == 304);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "", "Thu, 01 Jan 1970 00:00:00 GMT")
            .result_int() == 200);
  CHECK(site.call(http::verb::get, "/web/js/main.js", "", "yesterday").result_int() == 200);
  // If-None-Match decides when both are sent.
  CHECK(site.call(http::verb::get, "/web/js/main.js", "\"other\"", modified).result_int() == 200);

  // A changed file has a new tag.
  site.dir.file("web/js/main.js", "export const x = 22;\n");
  const auto changed = site.call(http::verb::get, "/web/js/main.js", tag);
  REQUIRE(changed.result_int() == 200);
  CHECK(changed[http::field::etag] != tag);

  for (const http::verb method : {http::verb::post, http::verb::put, http::verb::delete_}) {
    const auto answer = site.call(method, "/web/js/main.js");
    REQUIRE(answer.result_int() == 405);
    CHECK(answer[http::field::allow] == "GET, HEAD, OPTIONS");
    CHECK(answer[http::field::content_type] == "application/problem+json");
    CHECK(body_of(answer)["code"] == "MethodNotAllowed");
  }
  // OPTIONS says what may be done, as it does on the API's paths.
  const auto options = site.call(http::verb::options, "/web/js/main.js");
  CHECK(options.result_int() == 204);
  CHECK(options[http::field::allow] == "GET, HEAD, OPTIONS");
  CHECK(options.body().empty());
}

TEST_CASE("static files: the API serves the page when it has a web root, and only then") {
  const Site site;
  SECTION("with a web root") {
    ApiFixture f;
    api::ApiConfig config;
    config.static_dir = site.web.string();
    config.leaflet_dir = site.leaflet.string();
    const api::Api served(f.database, config);
    api::Request request{http::verb::get, "/", 11};
    const auto page = served(request);
    REQUIRE(page.result_int() == 200);
    CHECK(page[http::field::content_type] == "text/html; charset=utf-8");
    request.target("/web/vendor/leaflet/leaflet.js");
    CHECK(served(request).result_int() == 200);
    request.target("/api/v1/info");
    CHECK(served(request).result_int() == 200);  // the API is untouched
    request.target("/nothing");
    CHECK(served(request).result_int() == 404);
    request.target("/web/js/main.js");
    served.observe(request, served(request), std::chrono::microseconds(10));
    request.target("/metrics");
    CHECK_THAT(served(request).body(),
               Catch::Contains(R"(sunroute_http_requests_total{route="/web/*",status="200"} 1)"));
  }
  SECTION("without one, / is an unknown path like any other") {
    const ApiFixture f;
    require_not_found(f.call(http::verb::get, "/"));
    require_not_found(f.call(http::verb::get, "/web/index.html"));
  }
}

}  // namespace sunroute::test
