# HTTP transport tests: a real server on 127.0.0.1 and a free port, driven by a raw TCP client,
# with short deadlines from the Config so that the suite runs in seconds.
add_executable(http_tests
  test_client.cpp
  test_server.cpp
  test_limits.cpp
  test_shutdown.cpp
  test_lanes.cpp
  test_metrics.cpp
  test_load_client.cpp
)
target_link_libraries(http_tests PRIVATE sunroute_http sunroute_test_main sunroute_warnings)
# A broken server fails a test instead of hanging the run: every wait in the tests is bounded,
# and this bounds what they cannot (a run() that never returns).
catch_discover_tests(http_tests TEST_PREFIX "http: " PROPERTIES TIMEOUT 60)
