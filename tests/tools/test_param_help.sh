#!/bin/sh
# The --help of rbfrender, rbfbench and rbfview lists every render parameter the
# program takes as a number with the library's range, default and doc: for each
# row of `rbfrender --list-params` (lib/params/params.c's table) that the tools
# take as an option (param_probe names the option of each key), each program's
# help has the line "OPTION  RANGE (default DEFAULT)" and the doc on the next
# line, exactly as the table says. rbfbench takes some of them only: which ones
# rbfbench's own parser says (an "unknown option" is not taken), and its help
# must list those and no other. Rows with no numeric option (enums, bools,
# field sets, vectors, the BVH options) have hand-written options and are skipped.
# usage: test_param_help.sh PATH/TO/param_probe PATH/TO/rbfrender WORKDIR PATH/TO/rbfbench [PATH/TO/rbfview]
set -u
PROBE="$1"
R="$2"
D="$3"
BENCH="$4"
VIEW="${5:-}"
. "$(dirname "$0")/cli_lib.sh"

"$PROBE" >"$D/probes.txt" || { echo "FAIL param_probe"; exit 1; }
awk '{print $2, $1}' "$D/probes.txt" | sort -u >"$D/options.txt" # KEY OPTION
"$R" --list-params >"$D/table.md" || { echo "FAIL rbfrender --list-params"; exit 1; }
# KEY<TAB>DEFAULT<TAB>RANGE<TAB>DOC of each row of the Markdown table.
awk -F' [|] ' '/^[|] `/ { key = $1; sub(/^[|] `/, "", key); sub(/`$/, "", key)
                         doc = $6; sub(/ [|]$/, "", doc)
                         printf "%s\t%s\t%s\t%s\n", key, $3, $4, doc }' "$D/table.md" >"$D/rows.txt"
[ "$(wc -l <"$D/rows.txt")" -gt 20 ] || { echo "FAIL --list-params gave only $(wc -l <"$D/rows.txt") rows"; exit 1; }

"$R" --help >"$D/help.rbfrender" 2>&1 || fail "rbfrender --help exit code"
"$BENCH" --help >"$D/help.rbfbench" 2>&1 || fail "rbfbench --help exit code"
if [ -n "$VIEW" ]; then
  # No display: --help must answer before any window is opened.
  env -u DISPLAY -u WAYLAND_DISPLAY "$VIEW" --help >"$D/help.rbfview" 2>&1 || fail "rbfview --help exit code"
fi

# has_line FILE OPTION RANGE DEFAULT DOC: FILE has "  OPTION  RANGE (default DEFAULT)", then DOC.
has_line() {
  awk -v opt="$2" -v want="$3 (default $4)" -v doc="$5" '
    found { next }
    $1 == opt { rest = $0; sub(/^ *[^ ]+ +/, "", rest)
                if (rest == want && (getline nxt) > 0) { sub(/^ +/, "", nxt); if (nxt == doc) found = 1 } }
    END { exit !found }' "$1"
}
# lists FILE OPTION: FILE has OPTION as a parameter line (option, then a range and a default).
lists() { awk -v opt="$2" '$1 == opt && / [(]default [^)]*[)]$/ { f = 1 } END { exit !f }' "$1"; }

rows=0 checked=0 bench=0
tab=$(printf '\t')
while IFS="$tab" read -r key def range doc; do
  rows=$((rows + 1))
  opt=$(awk -v k="$key" '$1 == k { print $2 }' "$D/options.txt")
  [ -n "$opt" ] || continue
  checked=$((checked + 1))
  has_line "$D/help.rbfrender" "$opt" "$range" "$def" "$doc" ||
    fail "rbfrender --help lacks '$opt $range (default $def)' / '$doc'"
  if [ -n "$VIEW" ]; then
    has_line "$D/help.rbfview" "$opt" "$range" "$def" "$doc" ||
      fail "rbfview --help lacks '$opt $range (default $def)' / '$doc'"
  fi
  # Does rbfbench take it? Its parser answers (the file does not exist: nothing runs).
  "$BENCH" --file "$D/does-not-exist.xyz" --frames 1 "$opt" "$def" >"$D/out.txt" 2>&1
  if grep -q "unknown option '$opt'" "$D/out.txt"; then
    ! lists "$D/help.rbfbench" "$opt" || fail "rbfbench --help lists $opt, which rbfbench does not take"
  else
    bench=$((bench + 1))
    has_line "$D/help.rbfbench" "$opt" "$range" "$def" "$doc" ||
      fail "rbfbench --help lacks '$opt $range (default $def)' / '$doc'"
  fi
done <"$D/rows.txt"

[ "$checked" -gt 15 ] || fail "only $checked rows have an option"
[ "$bench" -gt 10 ] || fail "rbfbench takes only $bench of them"
[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "ok   $checked of $rows rows in the --help of rbfrender${VIEW:+, rbfview} and rbfbench ($bench of them)"
