#pragma once
// The schema as a list of migration steps. PRAGMA user_version holds the number of the last step
// applied; opening a database applies the missing ones, each in its own transaction (a failed
// step leaves the database at the step before). docs/STORE.md describes the tables.
#include <cstdint>
#include <span>
#include <string_view>

#include "server/db/sqlite.hpp"

namespace sunroute::db {

struct Migration {
  int version;            // user_version after this step: 1, 2, ... in order
  std::string_view what;  // for messages
  const char* sql;        // constant DDL, run with sqlite3_exec
};

// Every step, oldest first. A new step is appended; an applied step is never edited.
std::span<const Migration> migrations();

// The schema version this build writes (the last step's number).
int schema_version();

// PRAGMA application_id of a sunroute database ("SRDB"): tells our files from other SQLite files.
inline constexpr std::int32_t kApplicationId = 0x53524442;

// Brings `db` (the writer) up to the last of `steps`. Throws DbError(incompatible) for a
// database newer than `steps` or one that is not sunroute's, and the step's DbError when a
// step fails (that step is rolled back; the ones before it stay).
void migrate(Connection& db, std::span<const Migration> steps = migrations());

}  // namespace sunroute::db
