#!/usr/bin/env bash
# The restart benchmark of docs/PERFORMANCE.md: how long the first fleet write takes after a
# restart, as the fleet grows. For each fleet size N it posts N missions to the sample city's fleet
# one request at a time, stops the server (SIGTERM), starts it again on the same database and
# times the next mission's POST, which loads the fleet first: with checkpoints as served by
# default (--fleet-checkpoint-ms 200), and, as the baseline of the same run, without any (every
# restart replays the whole log, as before checkpoints).
#   scripts/fleet-restart.sh [SUNROUTE_BINARY] [N ...]     (default: 40 160 640)
# Prints a Markdown table; the times are curl's, client side, on 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."
binary=${1:-build/sunroute}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(40 160 640)
[ -x "$binary" ] || { echo "no $binary: build first (./dev test or cmake --build build)" >&2; exit 2; }
set -- "$binary" "$PWD"
# shellcheck source=../tests/integration/lib.sh
source tests/integration/lib.sh

# mission I: released 20 s after the one before from 08:00, to one of 400 landing places.
mission() {
  local i=$1
  printf '{"id":"m%d","to":"P%04d","release":"%s"}' "$i" $((1 + (i * 37) % 400)) \
    "$(date -u -d "2025-03-20 08:00:00 UTC + $((i * 20)) seconds" +%Y-%m-%dT%H:%M:%S)"
}

post() {  # post BODY: the status and the seconds, space-separated
  curl -s -o "$WORK/body" -w '%{http_code} %{time_total}' -X POST \
    -H 'Content-Type: application/json' --data "$1" "$BASE/api/v1/maps/1/missions"
}

# first_write_after_restart N CHECKPOINT_MS: the seconds of the first write after the restart,
# and how many logged writes that load replayed (from the server's metrics line, if any).
first_write_after_restart() {
  local n=$1 checkpoint_ms=$2 db=$WORK/fleet-$1-$2.db answer
  start_server "$db" --fleet-checkpoint-ms "$checkpoint_ms"
  for i in $(seq 0 $((n - 1))); do
    answer=$(post "$(mission "$i")")
    [ "${answer%% *}" = 201 ] || fail "mission $i: ${answer%% *}"
  done
  stop_server
  start_server "$db" --fleet-checkpoint-ms "$checkpoint_ms"
  answer=$(post "$(mission "$n")")
  [ "${answer%% *}" = 201 ] || fail "mission $n after the restart: ${answer%% *}"
  stop_server
  echo "${answer#* }"
}

echo "| missions in the fleet | first write after a restart, no checkpoints (baseline) | with checkpoints (200 ms) | ratio |"
echo "|---|---|---|---|"
for n in "${sizes[@]}"; do
  baseline=$(first_write_after_restart "$n" 1e15)
  checkpointed=$(first_write_after_restart "$n" 200)
  awk -v n="$n" -v a="$baseline" -v b="$checkpointed" \
    'BEGIN { printf "| %d | %.2f s | %.2f s | %.1fx |\n", n, a, b, a / b }'
done
