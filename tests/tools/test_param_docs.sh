#!/bin/sh
# docs/library.md's parameter table is what the library's table says
# (rbfrender --list-params prints lib/params/params.c's rows): a row added, renamed or
# given another default or range without the documentation fails here.
# usage: test_param_docs.sh PATH/TO/rbfrender PATH/TO/docs/library.md
set -eu
R="$1"
DOC="$2"
want=$(mktemp)
have=$(mktemp)
trap 'rm -f "$want" "$have"' EXIT
"$R" --list-params >"$want"
sed -n '/^<!-- begin: rbfrender --list-params -->$/,/^<!-- end: rbfrender --list-params -->$/p' "$DOC" |
  sed '1d;$d' >"$have"
[ -s "$have" ] || { echo "FAIL $DOC has no block between the --list-params markers"; exit 1; }
if ! diff -u "$have" "$want"; then
  echo "FAIL $DOC's parameter table differs from rbfrender --list-params (paste its output)"
  exit 1
fi
echo "ok   $DOC's parameter table is the library's ($(wc -l <"$want") lines)"
