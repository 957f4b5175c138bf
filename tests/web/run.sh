#!/usr/bin/env bash
# Runs one browser test file (ctest calls this; see CMakeLists.txt here):
#   tests/web/run.sh SUNROUTE_BIN SOURCE_DIR ARTIFACTS_DIR TEST_FILE
# playwright-core must be installed: npm ci --prefix tests/web (./dev test does it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export SUNROUTE_BIN=$1 SUNROUTE_SOURCE=$2 SUNROUTE_WEB_ARTIFACTS=$3
if [ ! -d "$here/node_modules/playwright-core" ]; then
  echo "playwright-core is not installed: run 'npm ci --prefix tests/web' (./dev test does)" >&2
  exit 1
fi
chromium=${CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$chromium" ]; then
  echo "no Chromium at $chromium: apt-get install chromium (./dev test does)" >&2
  exit 1
fi
cd "$here"
# No standard input: a test run from a terminal in the background must not stop on it.
exec node --test --test-reporter=spec "$4" </dev/null
