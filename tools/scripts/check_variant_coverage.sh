#!/usr/bin/env bash
# Fails when a compiled (backend x variant) kernel entry point is never run by
# the test suite: reruns ctest in BUILD_DIR (default build/) with
# RBFVOL_VARIANT_LOG set, so the library logs each entry point a test process
# ran, then lists them all (build/tests/variant_coverage). Backends the CPU
# lacks are listed as skipped.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
RBFVOL_VARIANT_LOG=$log ctest --test-dir "$build" --output-on-failure -j2 >/dev/null
"$build/tests/variant_coverage" "$log"
