find_package(Catch2 2.13 REQUIRED)
include(Catch)
# GDAL and PROJ here, where every suite that reads the sample city sees them (geo, cli, db, api).
find_package(GDAL 3.6 REQUIRED)
find_package(PROJ REQUIRED CONFIG)

# tests/ mirrors the source tree: core/, core/dispatch/, geo/, and the server's io/, cli/, db/,
# http/ and api/. Each folder is one suite: its own CMakeLists.txt, executable, ctest prefix and
# helper header. Every suite links Catch2's main (compiled once, here) and the temporary
# directory (temp_dir.hpp), which the suites that write files share.
add_library(sunroute_test_main STATIC test_main.cpp temp_dir.cpp)
target_include_directories(sunroute_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sunroute_test_main PUBLIC Catch2::Catch2 PRIVATE sunroute_warnings)

add_subdirectory(core)
add_subdirectory(core/dispatch)
add_subdirectory(geo)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(db)
add_subdirectory(http)
add_subdirectory(api)
add_subdirectory(integration)
add_subdirectory(web)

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
