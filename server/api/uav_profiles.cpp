#include "server/api/uav_profiles.hpp"

#include <nlohmann/json.hpp>

#include "server/api/json_body.hpp"
#include "server/io/json_text.hpp"
#include "server/io/uav_profile_json.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;

std::string profile_text(const UavProfile& profile) {
  return io::write_uav_profile(profile, profile.id == kPaperProfileId).dump();
}

UavProfile stored_profile(const db::StoredUavProfile& stored) {
  return io::read_uav_profile(json::parse(stored.profile_json), "");
}

void refuse_built_in(const std::string& id) {
  if (id == kPaperProfileId)
    fail(ErrorCode::conflict,
         "the built-in drone profile \"paper-2022\" cannot be changed or deleted; store yours "
         "under another id",
         "");
}

}  // namespace

std::optional<UavProfile> find_uav_profile(const db::Database& database, const std::string& id) {
  if (id == kPaperProfileId) return paper_2022_profile();
  if (!valid_profile_id(id)) return std::nullopt;
  const auto stored = database.load_uav_profile(id);
  if (!stored) return std::nullopt;
  return stored_profile(*stored);
}

void add_uav_profile_routes(const AddRoute& add, db::Database& database) {
  using http::verb;
  add(verb::get, "/api/v1/uav-profiles", [&database](const Call& call) {
    json profiles = json::array({io::write_uav_profile(paper_2022_profile(), true)});
    for (const db::StoredUavProfile& stored : database.list_uav_profiles())
      profiles.push_back(io::write_uav_profile(stored_profile(stored)));
    return json_response(call.request, json{{"profiles", profiles}}.dump());
  });
  add(verb::post, "/api/v1/uav-profiles", [&database](const Call& call) {
    const UavProfile profile = io::read_uav_profile(json_body(call), "");
    if (profile.id == kPaperProfileId)
      fail(ErrorCode::conflict, "\"paper-2022\" is the built-in drone profile", "/id");
    database.insert_uav_profile(profile.id, profile_text(profile));
    Response response = json_response(call.request, profile_text(profile), http::status::created);
    response.set(http::field::location, "/api/v1/uav-profiles/" + profile.id);
    return response;
  });
  add(verb::get, "/api/v1/uav-profiles/{profile}", [&database](const Call& call) {
    const std::string& id = call.path.at("profile");
    const auto profile = find_uav_profile(database, id);
    if (!profile) fail(ErrorCode::not_found, "no drone profile \"" + id + "\"");
    return json_response(call.request, profile_text(*profile));
  });
  add(verb::put, "/api/v1/uav-profiles/{profile}", [&database](const Call& call) {
    const std::string& id = call.path.at("profile");
    refuse_built_in(id);
    if (!valid_profile_id(id))
      fail(ErrorCode::invalid_value,
           "a drone profile's id is 1 to 64 characters of a-z, 0-9, '.', '_' and '-'", "");
    const json body = json_body(call);
    const UavProfile profile = io::read_uav_profile(body, "", id);
    if (profile.id != id)
      fail(ErrorCode::invalid_value,
           "the body's id \"" + profile.id + "\" is not the path's \"" + id + "\"", "/id");
    const bool created = database.put_uav_profile(id, profile_text(profile));
    Response response = json_response(call.request, profile_text(profile),
                                      created ? http::status::created : http::status::ok);
    if (created) response.set(http::field::location, "/api/v1/uav-profiles/" + id);
    return response;
  });
  add(verb::delete_, "/api/v1/uav-profiles/{profile}", [&database](const Call& call) {
    const std::string& id = call.path.at("profile");
    refuse_built_in(id);
    if (!valid_profile_id(id) || !database.delete_uav_profile(id))
      fail(ErrorCode::not_found, "no drone profile \"" + id + "\"");
    return no_content(call.request);
  });
}

}  // namespace sunroute::api
