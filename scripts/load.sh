#!/usr/bin/env bash
# The HTTP load benchmark of docs/PERFORMANCE.md: `sunroute load` against POST /api/v1/solve and
# POST /api/v1/maps/1/routes on the sample city, at 1, 16 and 64 connections, against a fresh
# `sunroute serve` with a temporary database. Needs jq (./dev installs it).
#   scripts/load.sh [SUNROUTE_BINARY] [SECONDS]
# The client is build/sunroute's `load` (LOAD_CLIENT=... for another), so that an older server
# binary, without the command, is measured by the same client.
set -euo pipefail
cd "$(dirname "$0")/.."
binary=${1:-build/sunroute}
seconds=${2:-10}
client=${LOAD_CLIENT:-build/sunroute}
work=$(mktemp -d)
server=""
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

. scripts/serve.sh
start_server load --max-connections 1024

printf '%s' '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"static"}' > "$work/route.json"
printf '%s' '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"dynamic"}' > "$work/dynamic.json"

# `sunroute load` (server/http/load_client.hpp): closed-loop, one request in flight per
# connection, latencies by answer: accepted (2xx), refused (503 Busy: the server shedding load),
# other answers, client time-outs (no answer within 2 s, as wrk's) and connection errors.
echo "| endpoint | connections | accepted/s | p50 ms | p99 ms | refused (503) | other | client time-outs |"
echo "|---|---|---|---|---|---|---|---|"
run() {
  local name=$1 path=$2 body=$3 connections=$4
  "$client" load "http://127.0.0.1:$port$path" --method POST --body "$body" \
    --connections "$connections" --seconds "$seconds" --timeout 2 |
    jq -r --arg name "$name" '"| \($name) | \(.connections) | \(.accepted_per_second | round) |" +
      " \(.accepted_p50_ms * 100 | round / 100) | \(.accepted_p99_ms * 100 | round / 100) |" +
      " \(.refused) | \(.other_status + .connection_errors) | \(.timeouts) |"'
}
for connections in 1 16 64; do run "POST /api/v1/solve (sample instance)" /api/v1/solve data/sample-instance.json "$connections"; done
for connections in 1 16 64; do run "POST routes, static" /api/v1/maps/1/routes "$work/route.json" "$connections"; done
for connections in 1 16 64; do run "POST routes, dynamic (kaplanis)" /api/v1/maps/1/routes "$work/dynamic.json" "$connections"; done
stop_server
# Overload: more clients than the server answers within its queue time-out (here 0.25 s): the
# ones it cannot start in time are refused at once with 503 Busy instead of waiting until their
# client gives up.
start_server load --max-connections 1024 --queue-timeout 0.25
run "POST routes, dynamic, --queue-timeout 0.25" /api/v1/maps/1/routes "$work/dynamic.json" 512
stop_server
