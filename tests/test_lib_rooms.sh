#!/usr/bin/env bash
# lib/'s house rules (docs/architecture.md, "The rooms of lib/"): no source file
# over 500 lines and no function over 120; one thread pool (only
# lib/runtime/workers.c starts threads or sets the MXCSR); the planner renders
# its pilots below rbf_render, never through it (no call cycle).
set -uo pipefail
lib="$1"
fail=0
cd "$lib" || exit 1
files=$(find . -name '*.c' -o -name '*.cpp' | sort)
for f in $files; do
  n=$(wc -l < "$f")
  [ "$n" -le 500 ] || { echo "FAIL: lib/${f#./} has $n lines (at most 500)"; fail=1; }
done
# a function runs from its signature's first line (a line at column 0 that
# opens a parameter list) to the } at column 0 that closes its { at column 0
for f in $files; do
  awk -v file="${f#./}" '
    /^[A-Za-z_].*\(/ && !/;[[:space:]]*$/ { sig = FNR; name = $0 }
    /^\{/ { start = sig; inside = 1 }
    /^\}/ && inside { len = FNR - start + 1; inside = 0
                      if (len > 120) { sub(/\(.*/, "", name); n = split(name, w, /[ *]+/)
                                       printf "FAIL: lib/%s: %s is %d lines (at most 120)\n", file, w[n], len; bad = 1 } }
    END { exit bad }' "$f" || fail=1
done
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
