#!/bin/sh
# rbfrender's command line: --help, exit code 2 for bad options, a tiny render
# to each format, --save-scene + --scene-file repeat the render bit for bit,
# --write-raw + --file round trip.
# usage: test_rbfrender.sh PATH/TO/rbfrender WORKDIR
set -u
R="$1"
D="$2"
. "$(dirname "$0")/cli_lib.sh"
SMALL="--scene uniform --n 2000 --width 48 --height 32 --threads 2"

expect_rc 0 "help" "$R" --help
grep -q -- "--scene-file" "$D/out.txt" || fail "help lists --scene-file"
expect_rc 2 "unknown option" "$R" --bogus
expect_rc 2 "missing value" "$R" --n
expect_rc 2 "bad number" "$R" --n 12x
expect_rc 2 "bad scene" "$R" --scene cube
expect_rc 2 "bad isa" "$R" --isa neon
expect_rc 2 "bad vector" "$R" --eye 1,2
expect_rc 2 "absurd n" "$R" --scene uniform --n 100000000000
expect_rc 2 "unknown tf" "$R" $SMALL --tf plasma
echo '{"render": {"dtt": 1}}' >"$D/bad.json"
expect_rc 2 "bad scene file" "$R" --scene-file "$D/bad.json"
grep -q "render.dtt" "$D/out.txt" || fail "scene-file error names the key"
expect_rc 2 "bad --dt (dt < 0), refused when parsed" "$R" $SMALL --dt -1
grep -q -- "--dt -1" "$D/out.txt" || fail "--dt message names the option"

for ext in png exr pfm; do
  expect_rc 0 "render .$ext" "$R" $SMALL -o "$D/a.$ext"
  [ -s "$D/a.$ext" ] || fail "wrote a.$ext"
done
grep -q "evaluations" "$D/out.txt" || fail "prints evaluations"

# PFM holds only the pixels (EXR files carry a capture date).
expect_rc 0 "save scene" "$R" $SMALL --tf hot --frames 2 -o "$D/b.pfm" --save-scene "$D/b.json"
grep -q "median" "$D/out.txt" || fail "prints the median for frames > 1"
expect_rc 0 "replay scene" "$R" --scene-file "$D/b.json" -o "$D/c.pfm"
if cmp -s "$D/b.pfm" "$D/c.pfm"; then pass "replay is bit-identical"; else fail "replay is bit-identical"; fi

expect_rc 0 "write raw" "$R" --scene nanosphere --n 3000 --write-raw "$D/p.rbfp"
[ -s "$D/p.rbfp" ] || fail "wrote p.rbfp"
expect_rc 0 "render raw file" "$R" --file "$D/p.rbfp" --width 32 --height 32 -o "$D/p.png"
printf 'XXXX' >"$D/bad.rbfp"
expect_rc 1 "bad raw file" "$R" --file "$D/bad.rbfp" --width 32 --height 32

echo "$((fails == 0 ? 1 : 0)) passed, $fails failed" >/dev/null
if [ "$fails" -eq 0 ]; then echo "rbfrender cli: all passed"; exit 0; fi
echo "rbfrender cli: $fails failed"
exit 1
