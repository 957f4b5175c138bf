#!/usr/bin/env bash
# SIGKILL in the middle of a stream of writes loses no write that was answered 2xx. Repeated
# ROUNDS times (default 20; scripts/crash.sh runs 1,000) on one database: start the server, run
# five writers at once (PATCHes of one place's rho to increasing values, routes, small map
# uploads, missions to the fleet of map 1, drone profiles), each recording what got a 2xx; kill -9 the server
# mid-stream; PRAGMA integrity_check must be ok; start it again and every acknowledged write must
# be there. The fleet is loaded again every round (its checkpoint restored, the log after it
# replayed): the server must say neither that the replay differs from the store nor that it could
# not use the checkpoint.
. "$(dirname "$0")/lib.sh"
command -v sqlite3 >/dev/null || fail "sqlite3 is not installed (./dev installs it)"

ROUNDS=${ROUNDS:-20}
DB=$WORK/sigkill.db
PLACE=/api/v1/maps/1/landing-places/P0001
# A small map to upload: the first 12 landing places.
jq -c '.features |= .[:12]' "$DATA/phoenix/geojson/landing_places.geojson" >"$WORK/small.geojson"

# Each writer stops at its first request without a 2xx answer (the server is gone) or at its
# bound. Lines in its log: "VALUE STATUS".
# rho_writer FIRST LAST LOG: PATCH rho = (v + RHO_OFFSET) / RHO_SCALE for v = FIRST..LAST, in
# order: increasing, from 0.01, and within (0, 1] for 4,000 rounds of PER_ROUND.
RHO_SCALE=10000000 RHO_OFFSET=100000
rho_writer() {
  local v code
  for ((v = $1; v <= $2; v++)); do
    code=$(curl -s -o /dev/null -w '%{http_code}' --max-time 20 -X PATCH \
      -H 'Content-Type: application/json' --data-binary "{\"rho\":$(awk "BEGIN{printf \"%.7f\", ($v + $RHO_OFFSET) / $RHO_SCALE}")}" \
      "$BASE$PLACE" 2>/dev/null) || true
    echo "$v ${code:-000}" >>"$3"
    case "$code" in 2??) ;; *) return 0 ;; esac
  done
}
# id_writer LOG COUNT CURL ARGS...: POSTs that answer 201 with a Location; logs "ID STATUS".
id_writer() {
  local log=$1 count=$2 i code location headers
  shift 2
  headers=$(mktemp)
  for ((i = 0; i < count; i++)); do
    code=$(curl -s -o /dev/null -D "$headers" -w '%{http_code}' --max-time 20 "$@" 2>/dev/null) || true
    location=$({ grep -i '^Location:' "$headers" || true; } | tr -d '\r' | sed 's#.*/##')
    echo "${location:--} ${code:-000}" >>"$log"
    case "$code" in 2??) ;; *) return 0 ;; esac
  done
}

# mission_writer FIRST LAST LOG: POST mission k<v> for v = FIRST..LAST, released 30 s apart
# (so each is at or after the fleet's clock); logs "V ID STATUS".
mission_writer() {
  local v code headers location release
  headers=$(mktemp)
  for ((v = $1; v <= $2; v++)); do
    release=$(date -u -d "2025-03-20 15:00:00 UTC + $((v * 30)) seconds" +%Y-%m-%dT%H:%M:%SZ)
    code=$(curl -s -o /dev/null -D "$headers" -w '%{http_code}' --max-time 20 -X POST \
      -H 'Content-Type: application/json' \
      --data-binary "{\"id\":\"k$v\",\"to\":\"P$(printf %04d $((1 + (v * 37) % 400)))\",\"release\":\"$release\"}" \
      "$BASE/api/v1/maps/1/missions" 2>/dev/null) || true
    location=$({ grep -i '^Location:' "$headers" || true; } | tr -d '\r' | sed 's#.*/##')
    echo "$v ${location:--} ${code:-000}" >>"$3"
    case "$code" in 2??) ;; *) return 0 ;; esac
  done
}

# profile_writer FIRST LAST LOG: PUT drone profile p<v> with max_range_km 1 + v / 100000 for
# v = FIRST..LAST; logs "V STATUS".
profile_writer() {
  local v code
  for ((v = $1; v <= $2; v++)); do
    code=$(curl -s -o /dev/null -w '%{http_code}' --max-time 20 -X PUT \
      -H 'Content-Type: application/json' \
      --data-binary "{\"max_range_km\":$(awk "BEGIN{printf \"%.5f\", 1 + $v / 100000}")}" \
      "$BASE/api/v1/uav-profiles/p$v" 2>/dev/null) || true
    echo "$v ${code:-000}" >>"$3"
    case "$code" in 2??) ;; *) return 0 ;; esac
  done
}

# check_acknowledged WHAT: every write acknowledged so far is in the server's answers.
check_acknowledged() {
  # rho: at least the last acknowledged value, at most the last one tried.
  if [ -n "$RHO_ACKED" ]; then
    http GET /api/v1/maps/1/landing-places
    expect_status 200 "$1: GET the landing places"
    local rho v
    rho=$(json '[.features[] | select(.properties.id == "P0001")][0].properties.rho')
    v=$(awk "BEGIN{printf \"%d\", $rho * $RHO_SCALE - $RHO_OFFSET + 0.5}")
    [ "$v" -ge "$RHO_ACKED" ] && [ "$v" -le "$RHO_TRIED" ] ||
      fail "$1: P0001's rho is $rho; the last acknowledged PATCH was value $RHO_ACKED (last tried $RHO_TRIED)"
  fi
  # routes and maps: every acknowledged id is there.
  http GET /api/v1/maps/1/routes
  expect_status 200 "$1: GET the routes"
  json '.routes[].id' | sort >"$WORK/routes.present"
  local missing
  missing=$(sort "$WORK/routes.acked" | comm -23 - "$WORK/routes.present" | head -n 5 | tr '\n' ' ')
  [ -z "$missing" ] || fail "$1: acknowledged routes are gone: $missing"
  http GET /api/v1/maps
  expect_status 200 "$1: GET the maps"
  json '.maps[].id' | sort >"$WORK/maps.present"
  missing=$(sort "$WORK/maps.acked" | comm -23 - "$WORK/maps.present" | head -n 5 | tr '\n' ' ')
  [ -z "$missing" ] || fail "$1: acknowledged maps are gone: $missing"
  # missions: as many as were acknowledged at least, and the last few by id, as posted
  if [ -s "$WORK/missions.acked" ]; then
    http GET "/api/v1/maps/1/missions?limit=1"
    expect_status 200 "$1: GET the missions"
    local total acked_count
    total=$(json '.total')
    acked_count=$(wc -l <"$WORK/missions.acked")
    [ "$total" -ge "$acked_count" ] ||
      fail "$1: the fleet has $total missions, $acked_count were acknowledged"
    local v mission
    while read -r v mission; do
      http GET "/api/v1/missions/$mission"
      expect_status 200 "$1: GET mission $mission"
      expect_json '.ref' "k$v" "$1: mission $mission"
    done < <(tail -n 3 "$WORK/missions.acked")
  fi
  # drone profiles: every acknowledged one, with its range
  http GET /api/v1/uav-profiles
  expect_status 200 "$1: GET the drone profiles"
  json '.profiles[].id' | sort >"$WORK/profiles.present"
  missing=$(sed 's/^/p/' "$WORK/profiles.acked" | sort | comm -23 - "$WORK/profiles.present" | head -n 5 | tr '\n' ' ')
  [ -z "$missing" ] || fail "$1: acknowledged drone profiles are gone: $missing"
  local profile
  for profile in $(tail -n 3 "$WORK/profiles.acked"); do
    http GET "/api/v1/uav-profiles/p$profile"
    expect_status 200 "$1: GET drone profile p$profile"
    expect_json '.max_range_km' "$(awk "BEGIN{print 1 + $profile / 100000}")" "$1: drone profile p$profile"
  done
  # ... whole: each acknowledged map has its 12 places
  local id
  for id in $(tail -n 3 "$WORK/maps.acked"); do
    http GET "/api/v1/maps/$id/landing-places"
    expect_status 200 "$1: GET map $id's places"
    expect_json '.features | length' 12 "$1: map $id's places"
  done
}

: >"$WORK/routes.acked"
: >"$WORK/maps.acked"
: >"$WORK/missions.acked"
: >"$WORK/profiles.acked"
PROFILE_NEXT=1
RHO_ACKED="" RHO_TRIED=""
PER_ROUND=2000  # rho values per round
MISSION_NEXT=1  # the next mission's number: after every one tried so far
total_rho=0 total_routes=0 total_maps=0 total_missions=0
for ((round = 1; round <= ROUNDS; round++)); do
  start_server "$DB"
  check_acknowledged "round $round, after the restart"
  log=$WORK/round.$round
  rho_writer $(((round - 1) * PER_ROUND + 1)) $((round * PER_ROUND)) "$log.rho" &
  w1=$!
  id_writer "$log.routes" 500 -X POST -H 'Content-Type: application/json' \
    --data-binary "$(route_body S01 P0250 static)" "$BASE/api/v1/maps/1/routes" &
  w2=$!
  id_writer "$log.maps" 200 -X POST -H 'Content-Type: application/geo+json' \
    --data-binary "@$WORK/small.geojson" "$BASE/api/v1/maps?name=round$round" &
  w3=$!
  mission_writer "$MISSION_NEXT" $((MISSION_NEXT + 999)) "$log.missions" &
  w4=$!
  profile_writer "$PROFILE_NEXT" $((PROFILE_NEXT + 999)) "$log.profiles" &
  w5=$!
  # Kill somewhere between 0.3 and 1.0 s into the stream.
  sleep "0.$((RANDOM % 8 + 3))"
  kill_server
  wait "$w1" "$w2" "$w3" "$w4" "$w5" || true
  if grep -E "replay differs from the store|checkpoint is not used" "$SERVER_LOG.err"; then
    fail "round $round: the fleet did not load as it was stored"
  fi

  # What was acknowledged this round.
  acked=$(awk '$2 ~ /^2/ {v = $1} END {print v}' "$log.rho")
  tried=$(tail -n 1 "$log.rho" | awk '{print $1}')
  [ -n "$acked" ] && RHO_ACKED=$acked
  [ -n "$tried" ] && RHO_TRIED=$tried
  awk '$2 ~ /^2/ {print $1}' "$log.routes" >>"$WORK/routes.acked"
  awk '$2 ~ /^2/ {print $1}' "$log.maps" >>"$WORK/maps.acked"
  touch "$log.missions"
  awk '$3 ~ /^2/ {print $1, $2}' "$log.missions" >>"$WORK/missions.acked"
  touch "$log.profiles"
  awk '$2 ~ /^2/ {print $1}' "$log.profiles" >>"$WORK/profiles.acked"
  last_profile=$(tail -n 1 "$log.profiles" | awk '{print $1}')
  [ -n "$last_profile" ] && PROFILE_NEXT=$((last_profile + 1))
  last_mission=$(tail -n 1 "$log.missions" | awk '{print $1}')
  [ -n "$last_mission" ] && MISSION_NEXT=$((last_mission + 1))
  n_rho=$(awk '$2 ~ /^2/' "$log.rho" | wc -l)
  n_routes=$(awk '$2 ~ /^2/' "$log.routes" | wc -l)
  n_maps=$(awk '$2 ~ /^2/' "$log.maps" | wc -l)
  n_missions=$(awk '$3 ~ /^2/' "$log.missions" | wc -l)
  n_profiles=$(awk '$2 ~ /^2/' "$log.profiles" | wc -l)
  total_profiles=$((${total_profiles:-0} + n_profiles))
  total_rho=$((total_rho + n_rho)) total_routes=$((total_routes + n_routes)) total_maps=$((total_maps + n_maps))
  total_missions=$((total_missions + n_missions))
  # Every writer was cut off by the kill (its last request got no answer), not by its bound.
  for kind in rho routes maps missions profiles; do
    [ -s "$log.$kind" ] || continue  # killed before its first request was sent
    last=$(tail -n 1 "$log.$kind" | awk '{print $NF}')
    case "$last" in 2??) fail "round $round: the $kind writer finished before the kill" ;; esac
    case "$last" in 000) ;; *) fail "round $round: a $kind write answered $last" ;; esac
  done

  integrity=$(sqlite3 "$DB" 'PRAGMA integrity_check' 2>&1) || true
  [ "$integrity" = ok ] || fail "round $round: PRAGMA integrity_check says: $integrity"
  fk=$(sqlite3 "$DB" 'PRAGMA foreign_key_check' 2>&1) || true
  [ -z "$fk" ] || fail "round $round: PRAGMA foreign_key_check says: $fk"
  note "round $round: killed after $n_rho PATCHes, $n_routes routes, $n_maps uploads, $n_missions missions, $n_profiles profiles acknowledged; integrity ok"
done

start_server "$DB"
check_acknowledged "after the last round"
http POST /api/v1/maps/1/missions -H 'Content-Type: application/json' \
  --data-binary "{\"id\":\"last\",\"to\":\"P0002\",\"release\":\"$(date -u -d "2025-03-20 15:00:00 UTC + $((MISSION_NEXT * 30)) seconds" +%Y-%m-%dT%H:%M:%SZ)\"}"
expect_status 201 "a mission after the last round (the fleet loads)"
if grep -E "replay differs from the store|checkpoint is not used" "$SERVER_LOG.err"; then
  fail "after the last round: the fleet did not load as it was stored"
fi
[ "$total_rho" -gt 0 ] && [ "$total_routes" -gt 0 ] && [ "$total_maps" -gt 0 ] && [ "$total_missions" -gt 0 ] &&
  [ "$total_profiles" -gt 0 ] ||
  fail "some writer was never acknowledged ($total_rho PATCHes, $total_routes routes, $total_maps uploads, $total_missions missions, $total_profiles profiles)"
stop_server
echo "sigkill: $ROUNDS kills, $total_rho PATCHes, $total_routes routes, $total_maps uploads and $total_missions missions and $total_profiles drone profiles acknowledged, none lost ($(elapsed) s)"
