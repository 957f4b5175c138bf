#!/usr/bin/env bash
# scripts/api-diff.sh OLD_BINARY NEW_BINARY [DIR]: the same requests (good and bad: routes,
# compare, solve, uploads, PATCHes, OGC API, fleet missions, closures, weather, simulations) to
# two sunroute builds, each on a fresh database with the sample city, and the answers compared
# byte for byte (status and body; timings, timestamps and the port left out). For refactorings
# that must not change an answer: build main in one tree and the change in another, then run it.
# Exit status 1 when an answer differs.
set -u
OLD=$1 NEW=$2 OUT=${3:-$(mktemp -d)}
DATA=$(cd "$(dirname "$0")/../data" && pwd)
rm -rf "$OUT"; mkdir -p "$OUT"
run() {
  local bin=$1 port=$2 dir=$3
  mkdir -p "$dir"
  "$bin" serve --db "$dir/s.db" --port "$port" --web-root "" >"$dir/log" 2>&1 &
  echo $! >"$dir/pid"
  for i in $(seq 50); do curl -s "http://127.0.0.1:$port/health" >/dev/null && return; sleep 0.2; done
}
run "$OLD" 18181 "$OUT/old"; run "$NEW" 18182 "$OUT/new"
req() {  # name method path [curl args...]
  local name=$1 method=$2 path=$3; shift 3
  for side in old:18181 new:18182; do
    local s=${side%%:*} p=${side##*:}
    curl -s -o "$OUT/$s/$name.body" -w '%{http_code}\n' -X "$method" "http://127.0.0.1:$p$path" "$@" >"$OUT/$s/$name.status"
    sed -i -E 's/"runtime_ms":[0-9.e+-]+/"runtime_ms":X/g; s/"created":"[^"]*"/"created":X/g; s/"(started|finished|updated)":"[^"]*"/"\1":X/g; s/127\.0\.0\.1:1818[12]/HOST/g' "$OUT/$s/$name.body"
  done
}
J=(-H "Content-Type: application/json")
req info GET /api/v1/info
req maps GET /api/v1/maps
req map1 GET /api/v1/maps/1
req map404 GET /api/v1/maps/99
req mapbad GET /api/v1/maps/abc
req r_ok POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00"}'
req r_dyn POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"dynamic"}'
req r_pts POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":[-112.07,33.45],"to":"P0250","depart":"2026-06-21T08:00:00"}'
req r_unknown_place POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P9999","depart":"2026-06-21T08:00:00"}'
req r_unknown_alg POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","algorithm":"x"}'
req r_goa_dyn POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","algorithm":"goa","charging":"dynamic"}'
req r_step POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","time_step_min":20}'
req r_badjson POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":'
req r_field POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","uav":1}'
req r_missing POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","depart":"2026-06-21T08:00:00"}'
req r_type POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":3,"depart":"2026-06-21T08:00:00"}'
req r_depart POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"noon"}'
req r_same POST /api/v1/maps/1/routes "${J[@]}" -d '{"from":"P0250","to":"P0250","depart":"2026-06-21T08:00:00"}'
req cmp POST /api/v1/maps/1/routes/compare "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","algorithms":["exact","cta","heuristic"]}'
req cmp_bad POST /api/v1/maps/1/routes/compare "${J[@]}" -d '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","algorithms":[]}'
req routes GET /api/v1/maps/1/routes
req route1 GET /api/v1/routes/1
req route1plan GET "/api/v1/routes/1?f=plan"
req route1kml GET "/api/v1/routes/1?f=kml"
req route1alt GET "/api/v1/routes/1?f=plan&altitude=900"
req route1f GET "/api/v1/routes/1?f=xyz"
req route404 GET /api/v1/routes/99
req solve POST /api/v1/solve "${J[@]}" --data-binary @"$DATA/sample-instance.json"
req solve_bad POST /api/v1/solve "${J[@]}" -d '{"nodes":[]}'
req method DELETE /api/v1/info
req nopath GET /api/v1/nothing
req patch PATCH /api/v1/maps/1/places/P0250 "${J[@]}" -d '{"rho":0.5}'
req patch_bad PATCH /api/v1/maps/1/places/P0250 "${J[@]}" -d '{"rho":5}'
req patch_404 PATCH /api/v1/maps/1/places/NOPE "${J[@]}" -d '{"rho":0.5}'
req patch_field PATCH /api/v1/maps/1/places/P0250 "${J[@]}" -d '{"name":"x"}'
req upload_empty POST "/api/v1/maps?format=geojson" -H "Content-Type: application/geo+json" --data-binary ''
req upload_fmt POST "/api/v1/maps?format=xyz" --data-binary 'x'
req upload_bad POST "/api/v1/maps?format=geojson" --data-binary '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"id":"P1","rho":3},"geometry":{"type":"Point","coordinates":[-112.07,33.45]}}]}'
req upload_nogeo POST "/api/v1/maps?format=geojson" --data-binary 'not json'
req ogc GET /ogcapi/collections
req ogc_items GET "/ogcapi/collections/map-1-landing-places/items?limit=2"
req ogc_bbox GET "/ogcapi/collections/map-1-landing-places/items?bbox=1,2,3"
req ogc_param GET "/ogcapi/collections/map-1-landing-places/items?colour=red"
req ogc_404 GET "/ogcapi/collections/nothing/items"
req m_post POST /api/v1/maps/1/missions "${J[@]}" -d '{"missions":[{"id":"M1","to":"P0250","release":"2026-06-21T08:00:00"}]}'
req m_dup POST /api/v1/maps/1/missions "${J[@]}" -d '{"missions":[{"id":"M1","to":"P0250","release":"2026-06-21T08:00:00"}]}'
req m_bad POST /api/v1/maps/1/missions "${J[@]}" -d '{"missions":[{"id":"M2","to":"P9999","release":"2026-06-21T08:00:00"}]}'
req m_list GET /api/v1/maps/1/missions
req uavs GET "/api/v1/maps/1/uavs?at=2026-06-21T09:00:00"
req uavs_bad GET "/api/v1/maps/1/uavs?at=noon"
req closure POST /api/v1/maps/1/closures "${J[@]}" -d '{"closures":[{"place":"P0100","from":"2026-06-21T08:00:00","to":"2026-06-21T12:00:00"}]}'
req closure_bad POST /api/v1/maps/1/closures "${J[@]}" -d '{"closures":[{"place":"NOPE","from":"2026-06-21T08:00:00","to":"2026-06-21T12:00:00"}]}'
req weather_bad POST /api/v1/maps/1/weather "${J[@]}" -d '{"type":"Feature"}'
req sim_bad POST /api/v1/maps/1/simulations "${J[@]}" -d '{"missions":5}'
req health GET /health
for side in old new; do kill "$(cat "$OUT/$side/pid")"; done
wait 2>/dev/null
n=0
for f in "$OUT"/old/*.status; do
  name=$(basename "$f" .status)
  if ! cmp -s "$OUT/old/$name.body" "$OUT/new/$name.body" || ! cmp -s "$f" "$OUT/new/$name.status"; then
    n=$((n+1)); echo "== $name: $(cat $f) vs $(cat $OUT/new/$name.status)"; diff <(head -c 600 "$OUT/old/$name.body") <(head -c 600 "$OUT/new/$name.body") | head -6
  fi
done
echo "$n differences in $(ls "$OUT"/old/*.status | wc -l) requests (answers in $OUT)"
[ "$n" -eq 0 ]
