# Browser tests of the map page (web/static/): Playwright (playwright-core from npm, pinned by
# package-lock.json here; ./dev test runs npm ci) driving Debian's Chromium (/usr/bin/chromium)
# headless against a real `sunroute serve` on a free port with a temporary database. Each file is
# one ctest test; screenshots go to web-artifacts/ in the build tree. One browser at a time
# (RESOURCE_LOCK): the machine has two cores.
set(SUNROUTE_WEB_ARTIFACTS ${PROJECT_BINARY_DIR}/web-artifacts)
function(sunroute_web_test name file)
  add_test(NAME "web: ${name}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:sunroute>
                   ${PROJECT_SOURCE_DIR} ${SUNROUTE_WEB_ARTIFACTS} ${file})
  set_tests_properties("web: ${name}" PROPERTIES TIMEOUT 300 RESOURCE_LOCK browser)
endfunction()

sunroute_web_test("the page loads with no console errors (laptop and phone widths)"
                  test_page_loads.mjs)
sunroute_web_test("planning by clicking draws the route, the schedule holds the API's numbers"
                  test_plan.mjs)
sunroute_web_test("compare shows at least three algorithms" test_compare.mjs)
sunroute_web_test("a stored drone profile plans with its parcel as through the API" test_drones.mjs)
sunroute_web_test("a GeoJSON download is a valid FeatureCollection" test_download.mjs)
sunroute_web_test("a bad upload shows its error" test_upload.mjs)
sunroute_web_test("errors in words (no route, server gone); places closed at the departure grey"
                  test_errors.mjs)
sunroute_web_test("the fleet view: missions, the time slider's UAVs, reservations, weather, a simulation"
                  test_fleet.mjs)
