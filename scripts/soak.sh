#!/usr/bin/env bash
# The soak of docs/RELIABILITY.md: a mixed load (wrk, Debian's package) against a fresh
# `sunroute serve` with a temporary database on the sample city, for MINUTES, sampling the
# server's resident memory (RSS) and open file descriptors every SAMPLE seconds, and counting
# the answers by status. Then it lets the server idle for a while and samples once more.
#   scripts/soak.sh [MINUTES] [CONNECTIONS] [SUNROUTE_BINARY]
# Prints a Markdown summary and writes the samples to $SOAK_OUT (default soak-samples.csv).
# Exits 1 when an answer was neither 2xx nor a deliberate 503 Busy/Unavailable, or when the
# RSS of the last minute is more than 10% above the RSS after warm-up (medians of a minute's
# samples; warm-up is the first tenth of the run, at least a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-60}
connections=${2:-32}
binary=${3:-build/sunroute}
sample=${SAMPLE:-5}
out=${SOAK_OUT:-soak-samples.csv}
command -v wrk >/dev/null || {
  echo "installing: wrk" >&2
  if [ "$(id -u)" -eq 0 ]; then apt-get install -y -qq wrk >&2; else sudo apt-get install -y -qq wrk >&2; fi
}
[ -x "$binary" ] || { echo "no $binary: build first (./dev test or cmake --build build)" >&2; exit 2; }
work=$(mktemp -d)
server=""
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

. scripts/serve.sh
start_server soak --max-connections 512

# The mix, by weight: what a dispatch tool, a QGIS user and the map page do at once. Reads
# (health, layers, OGC items, route lists), routes static and dynamic, solves, and PATCHes of
# one place's rho (writes, each a new map version). Every request is valid: anything but a 2xx
# (or a deliberate 503 when the work lane is full) is a defect.
sample_instance=$(jq -c . data/sample-instance.json)
cat >"$work/mix.lua" <<LUA
local mix = {
  {8, "GET", "/health", nil},
  {2, "GET", "/metrics", nil},
  {2, "GET", "/", nil},
  {4, "GET", "/api/v1/maps/1/landing-places", nil},
  {2, "GET", "/api/v1/maps/1/routes?limit=50", nil},
  {3, "GET", "/ogcapi/collections/map-1-route-stops/items?limit=100", nil},
  {2, "GET", "/ogcapi/collections/map-1-landing-places/items?limit=100&bbox=-112.2,33.3,-111.9,33.6", nil},
  {8, "POST", "/api/v1/maps/1/routes", '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"static"}'},
  {4, "POST", "/api/v1/maps/1/routes", '{"from":"S02","to":"P0100","depart":"2026-06-21T10:00:00","charging":"dynamic"}'},
  {2, "POST", "/api/v1/maps/1/routes/compare", '{"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"static","algorithms":["exact","w-dij"]}'},
  {2, "POST", "/api/v1/solve", [==[$sample_instance]==]},
  {1, "PATCH", "/api/v1/maps/1/landing-places/P0001", nil},
}
local total = 0
for _, entry in ipairs(mix) do total = total + entry[1] end
counts = {}
local threads = {}
local n = 0

function setup(thread)
  table.insert(threads, thread)
  thread:set("id", #threads)
end

function init(args)
  math.randomseed(os.time() + id * 7919)
end

function request()
  local r = math.random() * total
  for _, entry in ipairs(mix) do
    r = r - entry[1]
    if r <= 0 then
      local body = entry[4]
      local headers = {}
      if entry[2] == "PATCH" then
        n = n + 1
        body = string.format('{"rho":%.4f}', 0.2 + (n % 6000) / 10000)
      end
      if body then headers["Content-Type"] = "application/json" end
      return wrk.format(entry[2], entry[3], headers, body)
    end
  end
end

function response(status, headers, body)
  counts[status] = (counts[status] or 0) + 1
end

function done(summary, latency, requests)
  local all = {}
  for _, thread in ipairs(threads) do
    for status, count in pairs(thread:get("counts")) do
      all[status] = (all[status] or 0) + count
    end
  end
  local file = io.open("$work/statuses", "w")
  for status, count in pairs(all) do file:write(status, " ", count, "\n") end
  file:write("timeouts ", summary.errors.timeout, "\n")
  file:write("connect_errors ", summary.errors.connect, "\n")
  file:write("read_errors ", summary.errors.read, "\n")
  file:close()
end
LUA

rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$server/status"; }
fds() { find "/proc/$server/fd" -mindepth 1 -maxdepth 1 2>/dev/null | wc -l; }
echo "seconds,rss_kb,fds" >"$out"
start=$(date +%s)
(
  while kill -0 "$server" 2>/dev/null; do
    echo "$(($(date +%s) - start)),$(rss_kb),$(fds)" >>"$out"
    sleep "$sample"
  done
) &
sampler=$!

duration=$((minutes * 60))
echo "soak: $minutes min at $connections connections against port $port (samples: $out)" >&2
wrk -t2 -c"$connections" -d"${duration}s" --timeout 30s --latency -s "$work/mix.lua" \
  "http://127.0.0.1:$port" >"$work/wrk.out"
idle=${IDLE:-60}
sleep "$idle"
idle_rss=$(rss_kb)
idle_fds=$(fds)
kill "$sampler" 2>/dev/null || true
wait "$sampler" 2>/dev/null || true

# RSS swings by tens of MB as searches take memory and the server gives it back (malloc_trim),
# so a window is compared with a window: the median of the samples in the minute after warm-up
# (the first tenth of the run, at least a minute) against the median of the last minute's.
warm=$((duration / 10 < 60 ? 60 : duration / 10))
median() { sort -n | awk '{v[NR] = $1} END {print (NR ? v[int((NR + 1) / 2)] : 0)}'; }
warm_rss=$(awk -F, -v a="$warm" -v b="$((warm + 60))" 'NR > 1 && $1 >= a && $1 < b {print $2}' "$out" | median)
end_rss=$(awk -F, -v a="$((duration - 60))" -v b="$duration" 'NR > 1 && $1 >= a && $1 <= b {print $2}' "$out" | median)
peak_rss=$(awk -F, 'NR > 1 && $2 > m {m = $2} END {print m}' "$out")
peak_fds=$(awk -F, 'NR > 1 && $3 > m {m = $3} END {print m}' "$out")
requests=$(awk '/requests in/ {print $1}' "$work/wrk.out")
rps=$(awk '/Requests\/sec/ {print $2}' "$work/wrk.out")
p50=$(awk '$1 == "50%" {print $2}' "$work/wrk.out")
p99=$(awk '$1 == "99%" {print $2}' "$work/wrk.out")
ok=$(awk '$1 ~ /^2[0-9][0-9]$/ {n += $2} END {print n + 0}' "$work/statuses")
busy=$(awk '$1 == "503" {n += $2} END {print n + 0}' "$work/statuses")
bad=$(awk '$1 ~ /^[0-9]+$/ && $1 !~ /^2/ && $1 != "503" {n += $2} END {print n + 0}' "$work/statuses")
timeouts=$(awk '$1 == "timeouts" {print $2}' "$work/statuses")
socket_errors=$(awk '$1 ~ /_errors$/ {n += $2} END {print n + 0}' "$work/statuses")
growth=$(awk -v a="$warm_rss" -v b="$end_rss" 'BEGIN {printf "%+.1f", (b - a) * 100 / a}')

echo "| minutes | connections | requests | requests/s | p50 | p99 | 2xx | 503 | other | timeouts | socket errors | RSS after warm-up (median of a minute) | RSS in the last minute (median) | change | peak RSS | RSS idle ${idle} s | peak fds | fds idle |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
echo "| $minutes | $connections | $requests | $rps | $p50 | $p99 | $ok | $busy | $bad | $timeouts | $socket_errors | $((warm_rss / 1024)) MB | $((end_rss / 1024)) MB | $growth% | $((peak_rss / 1024)) MB | $((idle_rss / 1024)) MB | $peak_fds | $idle_fds |"
echo "statuses: $(sort -n "$work/statuses" | tr '\n' ' ')"
kill -TERM "$server"
wait "$server" || { echo "FAIL: the server did not exit cleanly" >&2; exit 1; }
server=""
status=0
[ "$bad" -eq 0 ] || { echo "FAIL: $bad answers were neither 2xx nor 503" >&2; status=1; }
[ "${timeouts:-0}" -eq 0 ] || { echo "FAIL: $timeouts requests timed out" >&2; status=1; }
awk -v a="$warm_rss" -v b="$end_rss" 'BEGIN {exit !(b <= a * 1.1)}' ||
  { echo "FAIL: RSS grew $growth% after warm-up (over 10%)" >&2; status=1; }
exit "$status"
