# Helpers for the integration tests: each test script is run by ctest as
#   bash SCRIPT.sh SUNROUTE_BINARY SOURCE_DIR
# and sources this file. It starts the real `sunroute serve` on 127.0.0.1 and a port the system
# picks, with a database in a temporary directory, and drives it with curl, raw requests over
# bash's /dev/tcp, GDAL's ogrinfo, jq and sqlite3. Every server it starts is killed at exit.
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 SUNROUTE_BINARY SOURCE_DIR" >&2
  exit 2
fi
SUNROUTE=$1
SRC=$2
DATA=$SRC/data
[ -x "$SUNROUTE" ] || { echo "FAIL: $SUNROUTE is not an executable" >&2; exit 1; }
for tool in curl jq ogrinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is not installed (./dev installs it)" >&2; exit 1; }
done

# Everything goes to 127.0.0.1 directly, never through a proxy (curl and GDAL read these).
unset http_proxy HTTP_PROXY https_proxy HTTPS_PROXY all_proxy ALL_PROXY
export no_proxy=127.0.0.1,localhost NO_PROXY=127.0.0.1,localhost

WORK=$(mktemp -d "${TMPDIR:-/tmp}/sunroute-integration.XXXXXX")
export TMPDIR=$WORK  # the server's upload directories, GDAL's and curl's scratch files
SERVER_PID=""
SERVER_LOG=""
PORT=""
BASE=""
STARTS=0
TEST_START=$(date +%s.%N)

_cleanup() {
  local status=$?
  if [ -n "$SERVER_PID" ] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -KILL "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
  fi
  # background helpers (writers, drips) of this script
  local child
  for child in $(jobs -p); do kill -KILL "$child" 2>/dev/null || true; done
  if [ "$status" -ne 0 ] && [ -n "${KEEP_WORK:-}" ]; then
    echo "(work directory kept: $WORK)" >&2
  else
    rm -rf "$WORK"
  fi
  exit "$status"
}
trap _cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

note() { echo "-- $*"; }

# fail MESSAGE: print it, the last answer and the server's log, and exit 1.
fail() {
  echo "FAIL: $*" >&2
  if [ -s "$WORK/body" ]; then
    echo "last answer (${STATUS:-?}): $(head -c 600 "$WORK/body" | tr -d '\0')" >&2
  fi
  if [ -n "$SERVER_LOG" ] && [ -f "$SERVER_LOG.err" ]; then
    echo "server stderr (last lines):" >&2
    tail -n 15 "$SERVER_LOG.err" >&2
  fi
  exit 1
}

elapsed() { echo "$(date +%s.%N) $TEST_START" | awk '{printf "%.1f", $1 - $2}'; }

# start_server DB [EXTRA SERVE OPTIONS...]: starts `sunroute serve` (THREADS workers, default 2)
# on a free port and waits for its "sunroute serving http://127.0.0.1:PORT/" line. Sets
# SERVER_PID, PORT and BASE.
start_server() {
  local db=$1
  shift
  STARTS=$((STARTS + 1))
  SERVER_LOG=$WORK/server.$STARTS
  : >"$SERVER_LOG.out"
  : >"$SERVER_LOG.err"
  "$SUNROUTE" serve --db "$db" --host 127.0.0.1 --port 0 --threads "${THREADS:-2}" \
    --seed-map "$DATA/phoenix/phoenix.gpkg" "$@" >"$SERVER_LOG.out" 2>"$SERVER_LOG.err" &
  SERVER_PID=$!
  local deadline=$((SECONDS + ${START_TIMEOUT:-60})) line=""
  while :; do
    line=$(grep -m1 -o 'sunroute serving http://127\.0\.0\.1:[0-9]*/' "$SERVER_LOG.err" || true)
    [ -n "$line" ] && break
    if ! kill -0 "$SERVER_PID" 2>/dev/null; then
      local status=0
      wait "$SERVER_PID" || status=$?
      SERVER_PID=""
      fail "sunroute serve exited with status $status before listening"
    fi
    [ "$SECONDS" -lt "$deadline" ] || fail "sunroute serve did not print its port within ${START_TIMEOUT:-60} s"
    sleep 0.05
  done
  PORT=${line##*:}
  PORT=${PORT%/}
  BASE=http://127.0.0.1:$PORT
}

# stop_server: SIGTERM, and the server must exit with status 0 within 20 s.
stop_server() {
  [ -n "$SERVER_PID" ] || return 0
  kill -TERM "$SERVER_PID"
  local deadline=$((SECONDS + 20))
  while kill -0 "$SERVER_PID" 2>/dev/null; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      kill -KILL "$SERVER_PID" 2>/dev/null || true
      wait "$SERVER_PID" 2>/dev/null || true
      SERVER_PID=""
      fail "sunroute serve did not exit within 20 s of SIGTERM"
    fi
    sleep 0.05
  done
  local status=0
  wait "$SERVER_PID" || status=$?
  SERVER_PID=""
  [ "$status" -eq 0 ] || fail "sunroute serve exited with status $status after SIGTERM (expected 0)"
  grep -q 'sunroute stopped' "$SERVER_LOG.err" || fail "sunroute serve did not say it stopped"
}

# kill_server: SIGKILL, no questions asked.
kill_server() {
  [ -n "$SERVER_PID" ] || return 0
  kill -KILL "$SERVER_PID" 2>/dev/null || true
  wait "$SERVER_PID" 2>/dev/null || true
  SERVER_PID=""
}

# http METHOD PATH [CURL OPTIONS...]: one request to the server. PATH is relative to BASE (or a
# whole URL). Sets STATUS (000 when there was no answer); the body is in $WORK/body and the
# header in $WORK/headers.
http() {
  local method=$1 target=$2
  shift 2
  case "$target" in http://*) ;; *) target=$BASE$target ;; esac
  : >"$WORK/headers"
  : >"$WORK/body"
  STATUS=$(curl -sS -X "$method" -o "$WORK/body" -D "$WORK/headers" -w '%{http_code}' \
    --max-time "${HTTP_TIMEOUT:-60}" "$@" "$target" 2>"$WORK/curl.err") || true
  [ -n "$STATUS" ] || STATUS=000
}

# header NAME: the value of a header of the last answer (the last one, if repeated).
header() {
  { grep -i "^$1:" "$WORK/headers" || true; } | tail -n 1 | cut -d: -f2- | tr -d '\r' | sed 's/^ *//'
}

# expect_status CODE WHAT: the last answer had that status.
expect_status() {
  [ "$STATUS" = "$1" ] || fail "$2: expected status $1, got $STATUS"
}

# expect_type TYPE WHAT: the last answer's Content-Type starts with TYPE.
expect_type() {
  local type
  type=$(header Content-Type)
  case "$type" in "$1"*) ;; *) fail "$2: expected Content-Type $1, got '$type'" ;; esac
}

# json FILTER: jq on the last answer's body (raw output).
json() { jq -r "$@" "$WORK/body"; }

# expect_json FILTER EXPECTED WHAT: jq's raw output of the last answer equals EXPECTED.
expect_json() {
  local got
  got=$(jq -r "$1" "$WORK/body" 2>/dev/null) || fail "$3: the answer is not JSON"
  [ "$got" = "$2" ] || fail "$3: $1 is '$got', expected '$2'"
}

# snapshot NAME PATH: GET PATH (200) and keep its body, normalised, as $WORK/NAME.json (what
# the restart tests compare before and after).
snapshot() {
  http GET "$2"
  expect_status 200 "GET $2"
  jq -S . "$WORK/body" >"$WORK/$1.json" || fail "GET $2 is not JSON"
}

# raw_request REQUEST [TIMEOUT]: send bytes (printf %b escapes) over a plain TCP connection and
# read until the server closes it (or TIMEOUT seconds pass). The answer is in $WORK/raw;
# RAW_STATUS is its status code (000 for no answer).
raw_request() {
  local request=$1 wait_s=${2:-5}
  : >"$WORK/raw"
  (
    exec 3<>"/dev/tcp/127.0.0.1/$PORT" || exit 1
    printf '%b' "$request" >&3 2>/dev/null || true
    timeout "$wait_s" cat <&3 >"$WORK/raw" 2>/dev/null || true
  ) || true
  RAW_STATUS=$(head -n 1 "$WORK/raw" | tr -d '\r' | awk '$1 ~ /^HTTP\// {print $2}')
  [ -n "$RAW_STATUS" ] || RAW_STATUS=000
}

# raw_header NAME: a header of the last raw answer.
raw_header() {
  sed -n '1,/^\r\{0,1\}$/p' "$WORK/raw" | { grep -i "^$1:" || true; } | tail -n 1 | cut -d: -f2- |
    tr -d '\r' | sed 's/^ *//'
}

# wait_healthy WHAT: GET /health answers 200 with "database":"ok".
expect_healthy() {
  http GET /health
  expect_status 200 "$1: GET /health"
  expect_json .database ok "$1: GET /health"
}

# ogr_summary FILE_OR_DATASOURCE [LAYER...]: ogrinfo -ro -so -al, to $WORK/ogr.txt.
ogr_summary() {
  ogrinfo -ro -so -al "$@" >"$WORK/ogr.txt" 2>"$WORK/ogr.err" ||
    fail "ogrinfo cannot open $1: $(head -c 400 "$WORK/ogr.err")"
}

# expect_ogr PATTERN WHAT: the last ogrinfo output has a line matching the extended regex.
expect_ogr() {
  grep -Eq -- "$1" "$WORK/ogr.txt" ||
    { echo "ogrinfo said:" >&2; head -n 60 "$WORK/ogr.txt" >&2; fail "$2: no line matches /$1/"; }
}

# A request body for a route on the sample city (map 1).
route_body() {  # route_body FROM TO CHARGING [EXTRA JSON MEMBERS]
  printf '{"from":"%s","to":"%s","depart":"2026-06-21T08:00:00","charging":"%s"%s}' \
    "$1" "$2" "$3" "${4:+,$4}"
}
