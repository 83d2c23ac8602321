#!/bin/sh
# usage: check_exports.sh CC NM LIBRARY.so HEADER
# The dynamic symbols LIBRARY.so defines must be exactly the functions HEADER
# declares (its own declarations, not those of headers it includes): nothing
# internal leaks (an embedder could bind to it, and names could clash), and
# nothing public is missing. Names starting with '_' (linker-made) and C++
# mangled names (_Z..., from inlined standard-library templates) are ignored.
set -eu
CC=$1 NM=$2 LIB=$3 HEADER=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM

# Declarations: preprocess the header (-P: no line markers, no comments) and
# take every rbf_ name followed by '(', minus those of the project headers it
# includes. Function-pointer members are "(*name)(" and are not matched.
"$CC" -E -P -I"$(dirname "$HEADER")" "$HEADER" > "$tmp/all.i"
for inc in $(sed -n 's/^#include "\(.*\)".*/\1/p' "$HEADER"); do
  # functions of included project headers belong to their own library
  "$CC" -E -P -I"$(dirname "$HEADER")" "$(dirname "$HEADER")/$inc" 2>/dev/null |
    grep -oE '\brbf_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d '( \t' >> "$tmp/included.txt" || true
done
touch "$tmp/included.txt"
sort -u "$tmp/included.txt" > "$tmp/included.sorted"
grep -oE '\brbf_[A-Za-z0-9_]+[[:space:]]*\(' "$tmp/all.i" | tr -d '( \t' | sort -u |
  comm -23 - "$tmp/included.sorted" > "$tmp/declared.txt"

"$NM" -D --defined-only "$LIB" | awk '{print $NF}' | grep -v '^_' | sort -u > "$tmp/exported.txt"

if [ ! -s "$tmp/declared.txt" ]; then
  echo "FAIL: no function declarations found in $HEADER"
  exit 1
fi
status=0
extra=$(comm -13 "$tmp/declared.txt" "$tmp/exported.txt")
missing=$(comm -23 "$tmp/declared.txt" "$tmp/exported.txt")
if [ -n "$extra" ]; then
  echo "FAIL: $(basename "$LIB") exports symbols $(basename "$HEADER") does not declare (hide them):"
  echo "$extra" | sed 's/^/  /'
  status=1
fi
if [ -n "$missing" ]; then
  echo "FAIL: $(basename "$HEADER") declares functions $(basename "$LIB") does not export:"
  echo "$missing" | sed 's/^/  /'
  status=1
fi
[ $status -eq 0 ] && echo "ok: $(basename "$LIB") exports the $(wc -l < "$tmp/declared.txt") functions of $(basename "$HEADER")"
exit $status
