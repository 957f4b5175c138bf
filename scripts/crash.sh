#!/usr/bin/env bash
# The crash loop of docs/RELIABILITY.md: ROUNDS times (default 1,000) on one database, start
# `sunroute serve`, run three writers at once (PATCHes, routes, map uploads), kill -9 the server
# mid-stream, check PRAGMA integrity_check and foreign_key_check, start it again and check that
# every write answered 2xx is there. The suite runs 20 rounds of the same script
# (tests/integration/test_sigkill.sh); this is the long run.
#   scripts/crash.sh [ROUNDS] [SUNROUTE_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-1000}
binary=${2:-build/sunroute}
[ -x "$binary" ] || { echo "no $binary: build first (./dev test or cmake --build build)" >&2; exit 2; }
ROUNDS=$rounds exec bash tests/integration/test_sigkill.sh "$binary" "$PWD"
