#!/usr/bin/env bash
# An upload that GDAL would read for ever (a GeoPackage whose landing places layer is a view over
# an endless recursive CTE) pins no worker and cannot keep the server from stopping:
#  1. with --import-timeout 2 the upload is answered 413, naming the file, layer and limit, and
#     the server still serves;
#  2. with a long import timeout, SIGTERM during the upload stops the server within its drain
#     timeout (the import in flight is interrupted when the drain time is over), exit status 0.
. "$(dirname "$0")/lib.sh"
command -v sqlite3 >/dev/null || fail "sqlite3 is not installed (./dev installs it)"

# The sample city with a layer endless_places: a view whose first feature never comes (every row
# of the endless counter is filtered out), registered as a features layer.
GPKG=$WORK/endless.gpkg
cp "$DATA/phoenix/phoenix.gpkg" "$GPKG"
sqlite3 "$GPKG" "
CREATE VIEW endless_places AS WITH RECURSIVE c(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM c)
  SELECT n AS fid, p.geom AS geom, 'X' || n AS id, 0.5 AS rho
  FROM c, (SELECT geom FROM landing_places LIMIT 1) AS p WHERE n < 0;
INSERT INTO gpkg_contents (table_name, data_type, identifier, srs_id)
  VALUES ('endless_places', 'features', 'endless_places', 4326);
INSERT INTO gpkg_geometry_columns VALUES ('endless_places', 'geom', 'POINT', 4326, 0, 0);" ||
  fail "cannot build the endless GeoPackage"

# 1. The import's deadline.
start_server "$WORK/deadline.db" --import-timeout 2
started=$(date +%s.%N)
HTTP_TIMEOUT=30 http POST '/api/v1/maps?name=endless' -H 'Content-Type: application/geopackage+sqlite3' \
  --data-binary "@$GPKG"
took=$(echo "$(date +%s.%N) $started" | awk '{printf "%.1f", $1 - $2}')
expect_status 413 "an endless upload with --import-timeout 2"
expect_type application/problem+json "the endless upload's problem"
expect_json .code TooBig "the endless upload's problem code"
case "$(json .detail)" in
  *"endless.gpkg, layer endless_places"*"limit of 2 s"*) ;;
  *) fail "the endless upload's detail does not name the file, layer and limit: $(json .detail)" ;;
esac
awk -v t="$took" 'BEGIN { exit !(t < 10) }' || fail "the endless upload took $took s to be refused"
note "refused in $took s: $(json .detail)"
expect_healthy "after the endless upload"
http GET /api/v1/maps
expect_json '.maps | length' 1 "no map stored from the endless upload"
stop_server

# 2. SIGTERM during an endless upload: the drain ends it.
start_server "$WORK/sigterm.db" --import-timeout 600 --drain-timeout 2
(curl -sS -o "$WORK/upload.body" -w '%{http_code}' --max-time 60 -X POST \
  -H 'Content-Type: application/geopackage+sqlite3' --data-binary "@$GPKG" \
  "$BASE/api/v1/maps?name=endless" >"$WORK/upload.status" 2>/dev/null || true) &
UPLOAD=$!
# The upload is in the import once the server has read it (its body is small): give it a moment.
sleep 1.5
kill -0 "$UPLOAD" 2>/dev/null || fail "the endless upload was answered before SIGTERM: $(cat "$WORK/upload.status")"
stopping=$(date +%s.%N)
kill -TERM "$SERVER_PID"
while kill -0 "$SERVER_PID" 2>/dev/null; do
  awk -v a="$(date +%s.%N)" -v b="$stopping" 'BEGIN { exit !(a - b < 15) }' || {
    kill -KILL "$SERVER_PID"
    fail "sunroute serve was still running 15 s after SIGTERM with an endless import in flight"
  }
  sleep 0.05
done
took=$(echo "$(date +%s.%N) $stopping" | awk '{printf "%.1f", $1 - $2}')
status=0
wait "$SERVER_PID" || status=$?
SERVER_PID=""
# The drain timeout is 2 s, the cancel's grace at most 1 s more.
awk -v t="$took" 'BEGIN { exit !(t <= 3.5) }' || fail "sunroute serve took $took s to stop (drain timeout 2 s)"
[ "$status" -eq 0 ] || fail "sunroute serve exited with status $status (expected 0: the import was interrupted)"
grep -q 'drain time over' "$SERVER_LOG.err" || fail "the server did not say the drain time was over"
grep -q 'sunroute stopped' "$SERVER_LOG.err" || fail "the server did not say it stopped"
wait "$UPLOAD" || true
note "stopped $took s after SIGTERM (exit 0); the upload got '$(cat "$WORK/upload.status")'"
[ "$(sqlite3 "$WORK/sigterm.db" 'SELECT count(*) FROM maps')" = 1 ] || fail "a map was stored from the endless upload"
echo "shutdown with an endless import: refused at its deadline, and SIGTERM stops the server ($(elapsed) s)"
