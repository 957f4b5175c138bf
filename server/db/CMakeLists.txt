# Persistence: maps, routes and the fleet's state in SQLite (the C API, no wrapper library).
# STRICT tables and sqlite3_changes64 need SQLite 3.37 (Debian 12 has 3.40).
find_package(SQLite3 3.37 REQUIRED)

add_library(sunroute_db STATIC
  sqlite.cpp
  wkb.cpp
  schema.cpp
  database.cpp
  fleet_tables.cpp
  uav_profiles.cpp
)
# The store uses geo/geo_map.hpp only, a header without GDAL: the include path is enough, and
# the store does not pull GDAL into what links it.
target_include_directories(sunroute_db PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sunroute_db PUBLIC SQLite::SQLite3 PRIVATE sunroute_warnings)
