#!/bin/sh
# usage: run_twice.sh COMMAND...
# Runs the MPI test twice; both runs must pass and print the same "digest"
# lines (FNV-1a of each image's bytes): repeated runs at one rank count give
# bit-identical images.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
for run in 1 2; do
  "$@" > "$tmp/out$run" 2>&1
  status=$?
  cat "$tmp/out$run"
  [ $status -eq 0 ] || { echo "FAIL: run $run exited $status"; exit 1; }
  grep '^digest ' "$tmp/out$run" > "$tmp/digest$run"
done
[ -s "$tmp/digest1" ] || { echo "FAIL: the test printed no digest"; exit 1; }
if ! cmp -s "$tmp/digest1" "$tmp/digest2"; then
  echo "FAIL: the two runs' images differ:"
  diff "$tmp/digest1" "$tmp/digest2"
  exit 1
fi
echo "ok: both runs gave the same $(wc -l < "$tmp/digest1") image digests"
