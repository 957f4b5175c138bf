// The store's drone profiles (issue 16; docs/STORE.md): one row per profile, its JSON as the
// API wrote it.
#include "server/db/database.hpp"
#include "server/db/database_impl.hpp"

namespace sunroute::db {
namespace {

constexpr const char* kSelectProfile =
    "SELECT id, profile_json, created_utc_s, updated_utc_s FROM uav_profiles";

StoredUavProfile profile_of(const Statement& row) {
  return {row.text(0), row.text(1), row.int64(2), row.int64(3)};
}

}  // namespace

std::vector<StoredUavProfile> Database::list_uav_profiles() const {
  return impl_->read([](Connection& c) {
    std::vector<StoredUavProfile> profiles;
    Statement rows = c.prepare(std::string(kSelectProfile) + " ORDER BY id");
    while (rows.step())
      profiles.push_back(profile_of(rows));
    return profiles;
  });
}

std::optional<StoredUavProfile> Database::load_uav_profile(const std::string& id) const {
  return impl_->read([&](Connection& c) -> std::optional<StoredUavProfile> {
    Statement row = c.prepare(std::string(kSelectProfile) + " WHERE id = ?1");
    if (!row.bind(1, id).step()) return std::nullopt;
    return profile_of(row);
  });
}

void Database::insert_uav_profile(const std::string& id, const std::string& profile_json) {
  impl_->write([&](Connection& c) {
    Statement taken = c.prepare("SELECT 1 FROM uav_profiles WHERE id = ?1");
    if (taken.bind(1, id).step())
      throw DbError(ErrorCode::conflict, "a drone profile \"" + id + "\" exists already");
    const std::int64_t now = now_utc_s();
    c.prepare(
         "INSERT INTO uav_profiles (id, profile_json, created_utc_s, updated_utc_s)"
         " VALUES (?1, ?2, ?3, ?3)")
        .bind_all(id, profile_json, now)
        .run();
    return 0;
  });
}

bool Database::put_uav_profile(const std::string& id, const std::string& profile_json) {
  return impl_->write([&](Connection& c) {
    const std::int64_t now = now_utc_s();
    c.prepare("UPDATE uav_profiles SET profile_json = ?2, updated_utc_s = ?3 WHERE id = ?1")
        .bind_all(id, profile_json, now)
        .run();
    if (c.changes() > 0) return false;
    c.prepare(
         "INSERT INTO uav_profiles (id, profile_json, created_utc_s, updated_utc_s)"
         " VALUES (?1, ?2, ?3, ?3)")
        .bind_all(id, profile_json, now)
        .run();
    return true;
  });
}

bool Database::delete_uav_profile(const std::string& id) {
  return impl_->write([&](Connection& c) {
    c.prepare("DELETE FROM uav_profiles WHERE id = ?1").bind(1, id).run();
    return c.changes() > 0;
  });
}

}  // namespace sunroute::db
