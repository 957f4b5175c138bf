# Integration tests: curl-driven scripts against the real `sunroute serve`, each on a free port of
# 127.0.0.1 with a temporary database (tests/integration/lib.sh). They need bash, curl, jq, zip,
# sqlite3 and GDAL's ogrinfo/ogr2ogr, all in ./dev's PACKAGES; a missing one fails the test.
function(sunroute_integration_test name script timeout)
  add_test(NAME "integration: ${name}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:sunroute>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties("integration: ${name}" PROPERTIES TIMEOUT ${timeout})
endfunction()

sunroute_integration_test("upload each format (GeoJSON, zipped Shapefile, GeoPackage, CSV, KML)"
                          test_uploads.sh 120)
sunroute_integration_test("routes in each charging mode, every export opened by ogrinfo, compare"
                          test_routes.sh 120)
sunroute_integration_test("OGC API - Features read by ogrinfo (OAPIF)" test_ogcapi.sh 120)
sunroute_integration_test("a table of bad requests, each a 4xx problem, and the server still serves"
                          test_bad_requests.sh 120)
sunroute_integration_test("routing work is bounded per request" test_bounds.sh 120)
sunroute_integration_test("a restart (SIGTERM, exit 0) keeps every map and route" test_restart.sh 120)
sunroute_integration_test("SIGKILL during writes loses no acknowledged write (20 rounds)"
                          test_sigkill.sh 180)
sunroute_integration_test("fleet: missions, rain rerouting, capacity, a restart that resumes"
                          test_fleet.sh 180)
sunroute_integration_test("an endless GeoPackage view: refused at the import deadline, SIGTERM still stops"
                          test_shutdown_import.sh 120)
