#pragma once
// Drone profiles over HTTP (issue 16; docs/API.md, "Drone profiles"): the built-in paper-2022,
// read-only, and the operators' own, stored in the database.
//   GET    /api/v1/uav-profiles          every profile, the built-in one first
//   POST   /api/v1/uav-profiles          a new one (201; 409 when the id is taken)
//   GET    /api/v1/uav-profiles/{id}     one (404 when unknown)
//   PUT    /api/v1/uav-profiles/{id}     create (201) or replace (200); the body's id, if any,
//                                        must be the path's
//   DELETE /api/v1/uav-profiles/{id}     204 (404 when unknown)
// Changing or deleting paper-2022 is 409 Conflict. Values out of range are 422 with a pointer.
#include <functional>
#include <optional>
#include <string>

#include "core/uav_profile.hpp"
#include "server/api/router.hpp"
#include "server/db/database.hpp"

namespace sunroute::api {

using AddRoute = std::function<void(http::verb, const std::string&, RouteHandler)>;
void add_uav_profile_routes(const AddRoute& add, db::Database& database);

// A profile by id: paper-2022, or the stored one; nothing when there is none. (A stored profile
// was checked when it was written; one that no longer reads is a bug, answered 500.)
std::optional<UavProfile> find_uav_profile(const db::Database& database, const std::string& id);

}  // namespace sunroute::api
