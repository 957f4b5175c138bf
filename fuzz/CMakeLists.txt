# Fuzz targets (docs/RELIABILITY.md): one executable per input the service reads from outside.
# With SUNROUTE_FUZZ (clang only, see the top-level CMakeLists.txt) each is a libFuzzer binary
# under ASan and UBSan, run by `./dev fuzz`; without it each is linked with replay_main.cpp, a
# plain main that feeds it every seed of fuzz/corpus/<target> and every recorded finding of
# fuzz/regressions/<target>, which the normal build's tests run.
add_library(sunroute_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(sunroute_fuzz_support PUBLIC sunroute_geo PRIVATE sunroute_warnings)
if(SUNROUTE_FUZZ)
  target_compile_definitions(sunroute_fuzz_support
                             PRIVATE SUNROUTE_FUZZ_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/ubsan.supp")
  # An open finding (docs/RELIABILITY.md) in code that is not fuzz/'s can have its file compiled
  # with that one check recoverable (set_source_files_properties ... COMPILE_OPTIONS
  # -fsanitize-recover=CHECK) and a line in fuzz/ubsan.supp, so that campaigns go on past it.
  # None is open now.
endif()

set(SUNROUTE_FUZZ_TARGETS)
function(sunroute_fuzz_target name source library)
  set(target fuzz_${name})
  if(SUNROUTE_FUZZ)
    add_executable(${target} ${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${source} replay_main.cpp)
  endif()
  target_link_libraries(${target} PRIVATE sunroute_fuzz_support ${library} sunroute_warnings)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  if(ARGN)
    target_compile_definitions(${target} PRIVATE ${ARGN})
  endif()
  if(BUILD_TESTING AND NOT SUNROUTE_FUZZ)
    add_test(NAME "fuzz: ${name} replays its seeds and regressions"
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties("fuzz: ${name} replays its seeds and regressions" PROPERTIES TIMEOUT 120)
  endif()
  set(SUNROUTE_FUZZ_TARGETS ${SUNROUTE_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

sunroute_fuzz_target(instance_json instance_json.cpp sunroute_io)
sunroute_fuzz_target(route_body route_body.cpp sunroute_io)
sunroute_fuzz_target(mission_body mission_body.cpp sunroute_io)
sunroute_fuzz_target(weather_body weather_body.cpp sunroute_io)
sunroute_fuzz_target(http_request http_request.cpp sunroute_api)
sunroute_fuzz_target(import_geojson import_file.cpp sunroute_io SUNROUTE_FUZZ_FORMAT=".geojson")
sunroute_fuzz_target(import_shapefile import_file.cpp sunroute_io SUNROUTE_FUZZ_FORMAT=".shp")
sunroute_fuzz_target(import_gpkg import_file.cpp sunroute_io SUNROUTE_FUZZ_FORMAT=".gpkg")
sunroute_fuzz_target(import_csv import_file.cpp sunroute_io SUNROUTE_FUZZ_FORMAT=".csv")
sunroute_fuzz_target(import_kml import_file.cpp sunroute_io SUNROUTE_FUZZ_FORMAT=".kml")

# `cmake --build build-fuzz --target fuzzers` builds the targets and what they link, not the
# rest of the project.
add_custom_target(fuzzers DEPENDS ${SUNROUTE_FUZZ_TARGETS})
