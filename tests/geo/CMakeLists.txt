# GIS tests: imports of every format and every kind of bad data, reprojection, partitioning,
# routes and map layers on real maps, exports read again with GDAL, fleet maps. They read the
# sample city in data/. What they share (geo_fixtures.hpp) is a library of its own: the io, CLI
# and API tests use it too.
add_library(sunroute_test_geo STATIC geo_fixtures.cpp)
target_link_libraries(sunroute_test_geo PUBLIC sunroute_geo GDAL::GDAL PROJ::proj sunroute_test_main
                      PRIVATE sunroute_warnings)
target_compile_definitions(sunroute_test_geo PUBLIC SUNROUTE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(geo_tests
  test_import.cpp
  test_import_deadline.cpp
  test_frame_clock.cpp
  test_regions.cpp
  test_export.cpp
  test_fleet.cpp
)
find_package(SQLite3 3.37 REQUIRED)  # test_import_deadline.cpp builds GeoPackages with views
target_link_libraries(geo_tests PRIVATE sunroute_test_geo SQLite::SQLite3 sunroute_warnings)
catch_discover_tests(geo_tests TEST_PREFIX "geo: ")
