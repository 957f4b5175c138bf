#!/usr/bin/env bash
# A restart keeps every map and route: upload a map, plan routes, change a landing place; stop
# the server with SIGTERM (it must exit 0); start it again on the same database; everything reads
# back the same, and the database is not seeded a second time.
. "$(dirname "$0")/lib.sh"
command -v zip >/dev/null || fail "zip is not installed (./dev installs it)"
command -v sqlite3 >/dev/null || fail "sqlite3 is not installed (./dev installs it)"

DB=$WORK/restart.db
(cd "$DATA/phoenix/shp" && zip -q -j "$WORK/city.shp.zip" ./*)

start_server "$DB"
http POST '/api/v1/maps?name=uploaded' -H 'Content-Type: application/zip' --data-binary "@$WORK/city.shp.zip"
expect_status 201 "upload a map"
MAP=$(json .id)
http POST "/api/v1/maps/$MAP/routes" -H "Content-Type: application/json" --data-binary "$(route_body S01 P0250 static)"
expect_status 201 "a route on the uploaded map"
ROUTE_A=$(header Location)
http POST /api/v1/maps/1/routes -H "Content-Type: application/json" --data-binary "$(route_body S02 P0100 dynamic '"charging_model":"solar-position"')"
expect_status 201 "a route on the sample city"
ROUTE_B=$(header Location)
http PATCH "/api/v1/maps/$MAP/landing-places/P0001" -H 'Content-Type: application/json' \
  --data-binary '{"rho":0.5,"capacity":7,"closed":[{"from":"2026-06-21T09:00","to":"2026-06-21T12:00"}]}'
expect_status 200 "PATCH a landing place"

paths=(/api/v1/maps "/api/v1/maps/$MAP" "/api/v1/maps/$MAP/landing-places" "/api/v1/maps/$MAP/stores"
  "/api/v1/maps/$MAP/regions" "/api/v1/maps/$MAP/routes" /api/v1/maps/1 /api/v1/maps/1/routes
  "$ROUTE_A" "$ROUTE_B" "$ROUTE_A?f=plan" /ogcapi/collections)
for i in "${!paths[@]}"; do snapshot "before.$i" "${paths[$i]}"; done
stop_server
note "stopped with SIGTERM: exit status 0"

[ "$(sqlite3 "$DB" 'PRAGMA integrity_check')" = ok ] || fail "PRAGMA integrity_check is not ok after SIGTERM"

start_server "$DB"
grep -q 'seeded map' "$SERVER_LOG.err" && fail "the restarted server seeded its database again"
for i in "${!paths[@]}"; do
  snapshot "after.$i" "${paths[$i]}"
  # /ogcapi/collections holds absolute links with the port, which changed.
  if [ "${paths[$i]}" = /ogcapi/collections ]; then
    sed -i -E 's#http://127\.0\.0\.1:[0-9]+/#http://HOST/#' "$WORK/before.$i.json" "$WORK/after.$i.json"
  fi
  cmp -s "$WORK/before.$i.json" "$WORK/after.$i.json" ||
    fail "GET ${paths[$i]} differs after the restart: $(diff "$WORK/before.$i.json" "$WORK/after.$i.json" | head -n 10)"
done
http GET "/api/v1/maps/$MAP/landing-places"
expect_json '[.features[] | select(.properties.id == "P0001")][0].properties | "\(.rho) \(.capacity)"' \
  "0.5 7" "the PATCHed place after the restart"
http GET "/api/v1/maps"
expect_json '.maps | length' 2 "the maps after the restart"
note "after the restart: ${#paths[@]} resources read back the same"

# A route planned after the restart gets a new id.
http POST /api/v1/maps/1/routes -H "Content-Type: application/json" --data-binary "$(route_body S01 P0250 static)"
expect_status 201 "a route after the restart"
[ "$(header Location)" != "$ROUTE_A" ] && [ "$(header Location)" != "$ROUTE_B" ] ||
  fail "a new route reused the id of an old one: $(header Location)"
stop_server
echo "restart: every map and route kept ($(elapsed) s)"
