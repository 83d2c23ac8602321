#!/usr/bin/env bash
# rbfrender's analysis options: each changes the image (PFM bytes differ from
# the plain render), bad values exit 2 with a message naming the option.
set -euo pipefail
render="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base=(--scene nanosphere --n 3000 --width 48 --height 48 --frames 1 --quiet --isa scalar)
"$render" "${base[@]}" -o "$tmp/plain.pfm"
for opt in "--light" "--light-dir 1,0,0" "--color-by x" "--color-by z --color-range -1:1" \
           "--fields 1" "--light --shininess 4 --specular 0.8" "--spheres 0.5" \
           "--spheres 0.5 --sphere-fields 1" "--spheres 0.5 --sphere-color 0.2,0.9,0.2"; do
  # shellcheck disable=SC2086
  "$render" "${base[@]}" $opt -o "$tmp/t.pfm"
  if cmp -s "$tmp/plain.pfm" "$tmp/t.pfm"; then
    echo "FAIL: $opt did not change the image"; exit 1
  fi
  echo "ok: $opt changes the image"
done
for bad in "--shininess 0" "--color-range 2:1" "--color-by mass" "--fields 1,x" "--light-dir 0,0,0" \
           "--spheres -1" "--sphere-color 1,x,0" "--sphere-fields -2"; do
  # shellcheck disable=SC2086
  if "$render" "${base[@]}" --light $bad -o "$tmp/t.pfm" 2> "$tmp/err"; then
    echo "FAIL: $bad accepted"; exit 1
  fi
  name=${bad%% *}
  grep -q -- "${name#--}" "$tmp/err" || { echo "FAIL: message for $bad: $(cat "$tmp/err")"; exit 1; }
  echo "ok: $bad refused: $(cat "$tmp/err")"
done
# balls larger than the support: refused before loading, naming --spheres and --sigma
if "$render" "${base[@]}" --spheres 3 -o "$tmp/t.pfm" 2> "$tmp/err"; then
  echo "FAIL: --spheres 3 (sigma 2) accepted"; exit 1
fi
grep -q -- "--spheres 3.*--sigma (2)" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; exit 1; }
echo "ok: --spheres 3 refused: $(cat "$tmp/err")"
# a field the scene lacks: refused after loading, naming --fields and the fields present
if "$render" "${base[@]}" --fields 5 -o "$tmp/t.pfm" 2> "$tmp/err"; then
  echo "FAIL: --fields 5 accepted"; exit 1
fi
grep -q -- "--fields 5: the particles have 2 fields (0, 1)" "$tmp/err" ||
  { echo "FAIL: message: $(cat "$tmp/err")"; exit 1; }
echo "ok: --fields 5 refused: $(cat "$tmp/err")"
