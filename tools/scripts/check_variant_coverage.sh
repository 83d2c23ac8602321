#!/usr/bin/env bash
# Fails when a compiled (backend x variant) kernel entry point is never run by
# the test suite. With a LOG the suite already wrote (RBFVOL_VARIANT_LOG set
# while it ran: the library logs each entry point a test process ran), it only
# checks that log; without one it reruns ctest in BUILD_DIR with the variable
# set. Either way build/tests/variant_coverage lists them all, and backends the
# CPU lacks are listed as skipped.
#   bash tools/scripts/check_variant_coverage.sh [BUILD_DIR [LOG]]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
if [ $# -ge 2 ]; then
  log=$2
  [ -s "$log" ] || { echo "check_variant_coverage: $log is missing or empty" >&2; exit 1; }
else
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  RBFVOL_VARIANT_LOG=$log ctest --test-dir "$build" --output-on-failure -j"$(nproc)" >/dev/null
fi
"$build/tests/variant_coverage" "$log"
