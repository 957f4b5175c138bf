find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Core tests: the routing core only (standard library), drawn maps and brute force.
add_executable(core_tests
  test_main.cpp
  ascii_map.cpp
  test_graph.cpp
  test_algorithms.cpp
  test_exact.cpp
  test_validator.cpp
  test_dynamic_exact.cpp
  test_dynamic_cta.cpp
  test_k_shortest.cpp
  test_solar.cpp
  test_constraints.cpp
)
target_link_libraries(core_tests PRIVATE sunroute_core Catch2::Catch2 sunroute_warnings)
catch_discover_tests(core_tests TEST_PREFIX "core: ")

# Dispatch tests: the fleet dispatcher of core/dispatch on drawn maps and seeded synthetic days.
add_executable(dispatch_tests
  test_main.cpp
  ascii_map.cpp
  dispatch/fleet_fixtures.cpp
  dispatch/test_dispatch.cpp
  dispatch/test_fleet_days.cpp
)
target_link_libraries(dispatch_tests PRIVATE sunroute_core Catch2::Catch2 sunroute_warnings)
catch_discover_tests(dispatch_tests TEST_PREFIX "dispatch: ")

# Edge tests: JSON reading and writing, and the command line, without a process.
add_executable(edge_tests
  test_main.cpp
  test_json.cpp
  test_cli.cpp
)
target_link_libraries(edge_tests PRIVATE sunroute_cli Catch2::Catch2 sunroute_warnings)
target_compile_definitions(edge_tests PRIVATE SUNROUTE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
catch_discover_tests(edge_tests TEST_PREFIX "edge: ")

# The code follows the repository's .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME "style: clang-format"
           COMMAND sh -c "git ls-files '*.cpp' '*.hpp' | xargs ${CLANG_FORMAT} --dry-run --Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The real executable: exit statuses as scripts see them.
add_test(NAME "process: solve the sample instance"
         COMMAND $<TARGET_FILE:sunroute> solve --instance ${PROJECT_SOURCE_DIR}/data/sample-instance.json)
add_test(NAME "process: bad input exits with status 2"
         COMMAND sh -c "echo '{' | '$<TARGET_FILE:sunroute>' solve --instance -; test $? -eq 2")

# GIS tests: imports of every format and every kind of bad data, reprojection, partitioning,
# exports read again with GDAL, and the QGroundControl plan. They read the sample city in data/.
find_package(GDAL 3.6 REQUIRED)
find_package(PROJ REQUIRED CONFIG)
add_executable(geo_tests
  test_main.cpp
  temp_dir.cpp
  geo/geo_fixtures.cpp
  geo/cli_run.cpp
  geo/test_import.cpp
  geo/test_frame_clock.cpp
  geo/test_regions.cpp
  geo/test_export.cpp
  geo/test_commands.cpp
  geo/test_fleet.cpp
  geo/test_fleet_files.cpp
  geo/test_simulate.cpp
)
target_include_directories(geo_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(geo_tests PRIVATE sunroute_cli sunroute_geo GDAL::GDAL PROJ::proj
                      Catch2::Catch2 sunroute_warnings)
target_compile_definitions(geo_tests PRIVATE SUNROUTE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
catch_discover_tests(geo_tests TEST_PREFIX "geo: ")

# The SQLite store and the HTTP server, each with its own tests.
add_subdirectory(db)
add_subdirectory(http)
add_subdirectory(api)
add_subdirectory(integration)
add_subdirectory(web)

# What QGIS's Temporal Controller needs, checked with GDAL's own ogrinfo (Debian's gdal-bin).
find_program(OGRINFO ogrinfo)
if(OGRINFO)
  set(ROUTE_FILE ${CMAKE_CURRENT_BINARY_DIR}/process-route.geojson)
  add_test(NAME "process: a routed GeoJSON has DateTime start_time and end_time (ogrinfo)"
           COMMAND sh -c "'$<TARGET_FILE:sunroute>' route --map '${PROJECT_SOURCE_DIR}/data/phoenix/phoenix.gpkg' --from S01 --to P0250 --depart 2026-06-21T08:00:00 --charging dynamic -o '${ROUTE_FILE}' && info=$('${OGRINFO}' -ro -so -al '${ROUTE_FILE}') && echo \"$info\" | grep -q 'start_time: DateTime' && echo \"$info\" | grep -q 'end_time: DateTime' && echo \"$info\" | grep -q 'Geometry: Unknown'")
  set(DAY_DIR ${CMAKE_CURRENT_BINARY_DIR}/process-day)
  add_test(NAME "process: a simulated day's GeoJSON has DateTime start_time and end_time (ogrinfo)"
           COMMAND sh -c "rm -rf '${DAY_DIR}' && '$<TARGET_FILE:sunroute>' missions --map '${PROJECT_SOURCE_DIR}/data/phoenix/phoenix.gpkg' --count 5 --seed 2 --out '${DAY_DIR}.csv' && '$<TARGET_FILE:sunroute>' simulate --map '${PROJECT_SOURCE_DIR}/data/phoenix/phoenix.gpkg' --missions '${DAY_DIR}.csv' --uavs-per-store 1 --quiet --out '${DAY_DIR}' >/dev/null && info=$('${OGRINFO}' -ro -so -al '${DAY_DIR}/day.geojson') && echo \"$info\" | grep -q 'start_time: DateTime' && echo \"$info\" | grep -q 'end_time: DateTime' && echo \"$info\" | grep -q 'uav: String'")
endif()
add_test(NAME "process: a route to an unknown place exits with status 2"
         COMMAND sh -c "'$<TARGET_FILE:sunroute>' route --map '${PROJECT_SOURCE_DIR}/data/phoenix/phoenix.gpkg' --from S01 --to NOPE --depart 2026-06-21T08:00:00 -o /dev/null; test $? -eq 2")
