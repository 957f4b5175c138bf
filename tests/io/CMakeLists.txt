# Edge tests of server/io: instances, plans, mission files and weather reports read and written
# as JSON (and CSV), every bad input with its code and pointer, and a route exported in every
# format and read again with GDAL.
add_executable(io_tests
  test_json.cpp
  test_fleet_files.cpp
  test_fleet_checkpoint.cpp
  test_route_export.cpp
)
target_link_libraries(io_tests PRIVATE sunroute_io sunroute_test_geo sunroute_warnings)
catch_discover_tests(io_tests TEST_PREFIX "edge: ")
