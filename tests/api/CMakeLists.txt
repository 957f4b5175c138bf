# The REST API as a function from request to response: no sockets, a temporary database.
add_executable(api_tests
  ../test_main.cpp
  ../temp_dir.cpp
  ../geo/geo_fixtures.cpp
  api_fixture.cpp
  test_api.cpp
  test_openapi.cpp
  test_static_files.cpp
  test_fleet_api.cpp
  test_errors.cpp
)
target_include_directories(api_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(api_tests PRIVATE sunroute_api sunroute_geo GDAL::GDAL PROJ::proj
                      Catch2::Catch2 sunroute_warnings)
target_compile_definitions(api_tests PRIVATE SUNROUTE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
catch_discover_tests(api_tests TEST_PREFIX "api: ")
