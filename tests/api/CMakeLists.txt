# The REST API as a function from request to response: no sockets, a temporary database.
add_executable(api_tests
  api_fixture.cpp
  test_api.cpp
  test_openapi.cpp
  test_static_files.cpp
  test_fleet_api.cpp
  test_fleet_door.cpp
  test_errors.cpp
  test_ogcapi_routes.cpp
  test_limits.cpp
  test_uav_profiles.cpp
)
target_link_libraries(api_tests PRIVATE sunroute_api sunroute_test_geo sunroute_warnings)
catch_discover_tests(api_tests TEST_PREFIX "api: ")
