#!/usr/bin/env bash
# Fleet dispatch against the real server: post missions (two by hand, a generated day as a batch,
# one to a point), report rain across one mission's path and check that the missions it changed
# fly no leg through the area while it rains and that the others kept their plans; stop the
# server with SIGTERM, start it again on the same database, and get the same missions,
# reservations and reports back; a write after the restart replays the fleet's log and agrees
# with the store.
. "$(dirname "$0")/lib.sh"
command -v sqlite3 >/dev/null || fail "sqlite3 is not installed (./dev installs it)"

DB=$WORK/fleet.db
JSON=(-H 'Content-Type: application/json')

start_server "$DB"

# Two missions near Papago (S06): A2's first leg crosses the storm below.
http POST /api/v1/maps/1/missions "${JSON[@]}" --data-binary \
  '{"missions":[{"id":"A1","to":"P0250","release":"2025-03-20T08:00:00"},{"id":"A2","to":"P0251","release":"2025-03-20T08:10:00"}]}'
expect_status 201 "post two missions"
[ "$(header Location)" = /api/v1/missions/1 ] || fail "Location is '$(header Location)'"
expect_json '.missions | map(.status) | join(",")' planned,planned "both planned"
expect_json .clock 2025-03-20T15:00:00Z "the fleet's clock is the first release"

http POST /api/v1/maps/1/missions "${JSON[@]}" --data-binary \
  '{"id":"point","to":[-112.05,33.47],"release":"2025-03-20T08:05:00"}'
expect_status 201 "a mission to a point"
POINT=$(header Location)
http GET "$POINT"
expect_json .plan.destination '@-112.0500000,33.4700000' "the point is a place of its own"

# Keep every plan, then the rain.
http GET /api/v1/maps/1/missions
expect_status 200 "list missions"
TOTAL=$(json .total)
[ "$TOTAL" -eq 3 ] || fail "the fleet has $TOTAL missions, expected 3"
for id in $(json '.missions[].id'); do
  http GET "/api/v1/missions/$id"
  jq -S .plan "$WORK/body" >"$WORK/plan.$id.json"
done
http POST /api/v1/maps/1/weather -H 'Content-Type: application/geo+json' --data-binary \
  '{"type":"Feature","properties":{"id":"storm-1","kind":"rain","from":"2025-03-20T08:05:00","to":"2025-03-20T10:00:00"},
    "geometry":{"type":"Polygon","coordinates":[[[-111.9875,33.4695],[-111.9825,33.4695],[-111.9825,33.4725],[-111.9875,33.4725],[-111.9875,33.4695]]]}}'
expect_status 200 "report rain"
CHANGED=$(json '[.changed[].id] | join(" ")')
[ -n "$CHANGED" ] || fail "the rain changed no mission"
expect_json '[.changed[].last_event.reason] | unique | join(",")' rain "every change is for the rain"
note "rain re-planned missions $CHANGED"

# A changed mission flies no leg that meets the storm (shrunk by ~20 m, see the API test) between
# 15:05Z and 17:00Z; the others are as they were.
legs_through_storm() {  # stdin: a mission; prints the legs in the window that meet the box
  jq -r '.plan | (.outbound, .inbound) | . as $s | range(0; length - 1) as $k |
         [$s[$k].depart, $s[$k + 1].arrive, $s[$k].position[0], $s[$k].position[1],
          $s[$k + 1].position[0], $s[$k + 1].position[1]] | @tsv' |
    awk -F'\t' -v w=-111.9873 -v e=-111.9827 -v s=33.4697 -v n=33.4723 '
      $2 >= "2025-03-20T15:05:00Z" && $1 <= "2025-03-20T17:00:00Z" {
        ax = $3; ay = $4; dx = $5 - $3; dy = $6 - $4; t0 = 0; t1 = 1; hit = 1
        split((-dx) " " dx " " (-dy) " " dy, p, " ")
        split((ax - w) " " (e - ax) " " (ay - s) " " (n - ay), q, " ")
        for (i = 1; i <= 4; i++) {
          if (p[i] == 0) { if (q[i] < 0) hit = 0; continue }
          t = q[i] / p[i]
          if (p[i] < 0) { if (t > t0) t0 = t } else { if (t < t1) t1 = t }
          if (t0 > t1) hit = 0
        }
        if (hit) print
      }'
}
for id in $(seq 1 "$TOTAL"); do
  http GET "/api/v1/missions/$id"
  expect_status 200 "GET mission $id"
  if [[ " $CHANGED " == *" $id "* ]]; then
    expect_json '.history[-1].kind' rerouted "mission $id's history"
    through=$(legs_through_storm <"$WORK/body")
    [ -z "$through" ] || fail "mission $id flies through the rain: $through"
  else
    jq -S .plan "$WORK/body" | cmp -s - "$WORK/plan.$id.json" || fail "mission $id changed without cause"
  fi
done

# A generated day of the sample city, posted as one batch after the rain (planned around it).
"$SUNROUTE" missions --map "$DATA/phoenix/phoenix.gpkg" --count 8 --seed 11 --out "$WORK/day.jsonl" ||
  fail "sunroute missions"
jq -s '{missions: .}' "$WORK/day.jsonl" >"$WORK/day.json"
http POST /api/v1/maps/1/missions "${JSON[@]}" --data-binary "@$WORK/day.json"
expect_status 201 "post a generated day"
expect_json '.missions | length' 8 "eight more missions"
# No place over its capacity, counted from the reservations (capacities from the map).
http GET /api/v1/maps/1/landing-places
jq -r '.features[].properties | "\(.id)\t\(.capacity)"' "$WORK/body" >"$WORK/capacity.tsv"
http GET /api/v1/maps/1/reservations
expect_status 200 "reservations"
jq -r '.reservations[] | "\(.place)\t\(.from)\t\(.to)\t\(.uav)"' "$WORK/body" >"$WORK/reservations.tsv"
over=$(awk -F'\t' 'NR == FNR { cap[$1] = $2; next }
  { n = ++count[$1]; p[$1, n] = $1; f[$1, n] = $2; t[$1, n] = $3; u[$1, n] = $4 }
  END {
    for (place in count) {
      if (!(place in cap)) continue
      for (i = 1; i <= count[place]; i++) {
        delete seen; inside = 0
        for (j = 1; j <= count[place]; j++)
          if (f[place, j] <= f[place, i] && f[place, i] <= t[place, j] && !(u[place, j] in seen)) {
            seen[u[place, j]] = 1; inside++
          }
        if (inside > cap[place]) print place, f[place, i], inside, cap[place]
      }
    }
  }' "$WORK/capacity.tsv" "$WORK/reservations.tsv")
[ -z "$over" ] || fail "places over capacity: $over"

http GET '/api/v1/maps/1/uavs?at=2025-03-20T15:05:00Z'
expect_status 200 "UAVs at 08:05"
expect_json '[.uavs[] | select(.mission_ref == "A1")][0].state' flying "A1's UAV in the air at 08:05"
expect_json '[.uavs[] | select(.state == "idle")] | all(.energy == 1)' true "idle UAVs at home are full"

paths=(/api/v1/maps/1/missions /api/v1/maps/1/reservations /api/v1/maps/1/weather "$POINT")
for id in $CHANGED; do paths+=("/api/v1/missions/$id"); done
for i in "${!paths[@]}"; do snapshot "before.$i" "${paths[$i]}"; done
INPUTS=$(sqlite3 "$DB" 'SELECT count(*) FROM fleet_inputs WHERE map_id = 1')
[ "$INPUTS" -eq 4 ] || fail "the fleet's log has $INPUTS calls, expected 4"
stop_server
note "stopped with SIGTERM after $INPUTS calls"

start_server "$DB"
for i in "${!paths[@]}"; do
  snapshot "after.$i" "${paths[$i]}"
  cmp -s "$WORK/before.$i.json" "$WORK/after.$i.json" ||
    fail "GET ${paths[$i]} differs after the restart: $(diff "$WORK/before.$i.json" "$WORK/after.$i.json" | head -n 10)"
done
note "after the restart: ${#paths[@]} resources read back the same"

# The next write replays the log: it must find what the store has, and go on from there.
http POST /api/v1/maps/1/missions "${JSON[@]}" --data-binary \
  '{"id":"after","to":"P0252","release":"2025-03-20T10:00:00"}'
expect_status 201 "a mission after the restart"
grep -q 'replay differs' "$SERVER_LOG.err" && fail "the replay after the restart differs from the store"
http POST /api/v1/maps/1/missions "${JSON[@]}" --data-binary '{"id":"A1","to":"P0250","release":"2025-03-20T10:00:00"}'
expect_status 409 "a mission id used before the restart"
http GET /api/v1/maps/1/missions
expect_json .total 12 "twelve missions"
stop_server
note "done in $(elapsed) s"
