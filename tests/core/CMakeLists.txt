# Core tests: the routing core only (standard library), drawn maps and brute force. What they
# share (core_fixtures.hpp) is a library of its own: the dispatch tests draw their maps with it.
add_library(sunroute_test_core STATIC core_fixtures.cpp)
target_link_libraries(sunroute_test_core PUBLIC sunroute_core sunroute_test_main
                      PRIVATE sunroute_warnings)

add_executable(core_tests
  test_graph.cpp
  test_algorithms.cpp
  test_exact.cpp
  test_validator.cpp
  test_dynamic_exact.cpp
  test_dynamic_cta.cpp
  test_k_shortest.cpp
  test_solar.cpp
  test_constraints.cpp
  test_constraints_exact.cpp
  test_limits.cpp
  test_sun_ladder.cpp
  test_uav_profile.cpp
)
target_link_libraries(core_tests PRIVATE sunroute_test_core sunroute_warnings)
catch_discover_tests(core_tests TEST_PREFIX "core: ")
