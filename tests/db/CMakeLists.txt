# The SQLite store: round trips (a hand-built map and the Phoenix sample city), migrations,
# failures that change nothing, SIGKILL, corruption, threads. Each test uses a temporary file.
find_package(Threads REQUIRED)
add_executable(db_tests
  db_support.cpp
  test_database.cpp
  test_migrations.cpp
  test_failures.cpp
  test_concurrency.cpp
  test_wkb.cpp
)
# sunroute_geo and GDAL: the tests import the sample city and read WKB with GDAL.
target_link_libraries(db_tests PRIVATE sunroute_db sunroute_geo GDAL::GDAL Threads::Threads
                      sunroute_test_main sunroute_warnings)
target_compile_definitions(db_tests PRIVATE SUNROUTE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
catch_discover_tests(db_tests TEST_PREFIX "db: ")
