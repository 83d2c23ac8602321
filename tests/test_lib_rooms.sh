#!/usr/bin/env bash
# lib/'s own house rules (docs/architecture.md, "The rooms of lib/"; lengths and
# cycles are tests/package/check_house.py's): one thread pool (only
# lib/runtime/workers.c starts threads or sets the MXCSR); the planner renders
# its pilots below rbf_render, never through it (no call cycle).
set -uo pipefail
lib="$1"
fail=0
cd "$lib" || exit 1
files=$(find . -name '*.c' -o -name '*.cpp' | sort)
# file and function lengths and call cycles: tests/package/check_house.py
for f in $(grep -lE '\bpthread_create\b|_mm_setcsr' $files); do
  [ "$f" = ./runtime/workers.c ] ||
    { echo "FAIL: lib/${f#./} starts threads or sets the MXCSR: that is lib/runtime/workers.c's job"; fail=1; }
done
if grep -nE '\brbf_render(_traced)?[[:space:]]*\(' planner/*.c; then
  echo "FAIL: the planner calls rbf_render, which calls the planner (its pilots use rbf_frame_render)"
  fail=1
fi
[ "$fail" = 0 ] && echo "ok: lib/ keeps its rooms' rules"
exit "$fail"
