# Edge tests of server/cli: the subcommands as functions of (arguments, streams), without a
# process: solve, experiment and bench, and the GIS and fleet commands on the sample city, their
# files read again with GDAL.
add_executable(cli_tests
  cli_run.cpp
  test_cli.cpp
  test_commands.cpp
  test_simulate.cpp
)
target_link_libraries(cli_tests PRIVATE sunroute_cli sunroute_test_geo sunroute_warnings)
catch_discover_tests(cli_tests TEST_PREFIX "edge: ")
