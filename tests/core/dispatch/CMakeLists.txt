# Dispatch tests: the fleet dispatcher of core/dispatch on drawn maps and seeded synthetic days.
add_executable(dispatch_tests
  fleet_fixtures.cpp
  test_dispatch.cpp
  test_fleet_days.cpp
  test_report_bounds.cpp
)
target_link_libraries(dispatch_tests PRIVATE sunroute_test_core sunroute_warnings)
catch_discover_tests(dispatch_tests TEST_PREFIX "dispatch: ")
