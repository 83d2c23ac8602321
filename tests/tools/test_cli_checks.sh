#!/bin/sh
# rbfrender and rbfload: outputs checked before any work, --quiet, --help, and
# messages that say what is wrong (each checked by its wording).
# usage: test_cli_checks.sh PATH/TO/rbfrender PATH/TO/rbfload WORKDIR
set -u
R="$1"
L="$2"
D="$3"
. "$(dirname "$0")/cli_lib.sh"
SMALL="--scene uniform --n 500 --width 16 --height 16 --threads 1"

expect_rc 0 "rbfload --help" "$L" --help
has "usage: rbfload FILE" "rbfload --help prints the usage"
expect_rc 2 "rbfload bad option" "$L" --bogus
has "unexpected argument '--bogus'" "rbfload names the bad option"

# Output paths: refused before rendering (no "render" line is printed).
expect_rc 2 "-o unknown extension" "$R" $SMALL -o "$D/x.jpg"
has "unknown image format (expected .png, .exr, .pfm or .raw)" "-o extension message"
grep -q "^render" "$D/out.txt" && fail "-o checked before rendering"
expect_rc 1 "-o missing directory" "$R" $SMALL -o "$D/nope/x.png"
has "directory '$D/nope' does not exist" "-o directory message"
grep -q "^bvh" "$D/out.txt" && fail "-o checked before loading"
expect_rc 2 "-o a directory" "$R" $SMALL -o "$D/"
has "is a directory" "-o directory-as-file message"
expect_rc 1 "--save-scene missing directory" "$R" $SMALL --save-scene "$D/nope/s.json"
has "--save-scene '$D/nope/s.json': directory" "--save-scene message"

# --quiet: nothing on stdout, the image is still written.
"$R" $SMALL --quiet -o "$D/q.png" >"$D/q.out" 2>"$D/q.err"
if [ $? -eq 0 ] && [ ! -s "$D/q.out" ] && [ ! -s "$D/q.err" ] && [ -s "$D/q.png" ]; then
  pass "--quiet prints nothing"; else fail "--quiet prints nothing"; cat "$D/q.out"; fi
"$R" $SMALL --quiet -o "$D/q.jpg" >"$D/q.out" 2>"$D/q.err"
if [ -s "$D/q.err" ] && [ ! -s "$D/q.out" ]; then pass "--quiet still prints errors"
else fail "--quiet still prints errors"; fi

# Radii and values the renderer cannot use, named as such (they used to say
# "must be finite and > 0" or "unknown colour map 'viridis'").
printf '2\n\nC 0 0 0\nC 1 0 0\n' >"$D/a.xyz"
expect_rc 1 "radius 2e19" "$R" --file "$D/a.xyz" --radius-mode constant --radius 2e19 --width 8 --height 8
has "the radius is 2e+19, too large: radii must be at most 1e+18" "huge radius message"
expect_rc 1 "radius 1e-40" "$R" --file "$D/a.xyz" --radius-mode constant --radius 1e-40 --width 8 --height 8
has "too small: radii must be at least 1e-18" "denormal radius message"
grep -q "colour map" "$D/out.txt" && fail "tiny radius does not blame the colour map"
# raw file: 2 particles, constant radius 0.5, constant value +inf
printf 'RBFP\001\000\000\000\002\000\000\000\000\000\000\000\000\000\000\000\001\000\000\000\000\000\000\077\000\000\200\177' >"$D/inf.rbfp"
printf '\000\000\000\000\000\000\000\000\000\000\000\000\000\000\200\077\000\000\000\000\000\000\000\000' >>"$D/inf.rbfp"
expect_rc 1 "infinite constant value" "$R" --file "$D/inf.rbfp" --width 8 --height 8
has "the constant value is inf: values must be finite" "infinite value message"
grep -q "viridis" "$D/out.txt" && fail "infinite value does not blame viridis"
expect_rc 2 "--eye 1e308" "$R" $SMALL --eye 1e308,0,0
has "camera eye (1e+308, 0, 0) is out of range" "far eye message"
grep -q "equals look_at" "$D/out.txt" && fail "far eye is not 'eye equals look_at'"

# ParaView maps: three points at one x are a step; a real decrease says where.
echo '[{"Name":"m","RGBPoints":[0,0,0,0, 0,1,0,0, 0,1,1,1, 1,1,1,1]}]' >"$D/m3.json"
expect_rc 0 "ParaView map with three equal x" "$R" $SMALL --tf "$D/m3.json"
echo '[{"Name":"m","RGBPoints":[0,0,0,0, 1,1,0,0, 0.5,1,1,1]}]' >"$D/md.json"
expect_rc 1 "ParaView map with decreasing x" "$R" $SMALL --tf "$D/md.json"
has "x values decrease at entry 8 (0.5 after 1)" "decreasing x message"

# Transfer functions from the command line.
expect_rc 2 "--range without colon" "$R" $SMALL --range 5
has "--range needs LO:HI (finite, LO < HI) or auto, got '5'" "--range message"
expect_rc 2 "--range reversed" "$R" $SMALL --range 2:1
expect_rc 2 "--log with a range through 0" "$R" $SMALL --range -1:2 --log
has "--log needs a range above 0" "--log range message"
expect_rc 0 "--range saved" "$R" $SMALL --range 0.5:2.5 --colormap inferno --save-scene "$D/r.json"
grep -Eq '"range":[[:space:]]*\[0.5, 2.5\]' "$D/r.json" && pass "range recorded" || fail "range recorded"
grep -Eq '"colormap":[[:space:]]*"inferno"' "$D/r.json" && pass "colour map recorded" || fail "colour map recorded"
# signed values (charges of both signs): a diverging map centred at 0
cat >"$D/ions.extxyz" <<'XYZ'
4
Properties=species:S:1:pos:R:3:charge:R:1
Na 0 0 0 1
Cl 2.8 0 0 -1
Na 2.8 2.8 0 1
Cl 0 2.8 0 -1
XYZ
expect_rc 0 "signed values" "$R" --file "$D/ions.extxyz" --value-column charge --width 16 --height 16
has "signed" "signed field detected"
has "tfns        1 (diverging)" "diverging map for a signed field"
has "classify    range -" "range centred at 0"
expect_rc 0 "element fields get CPK colours" "$R" --file "$D/ions.extxyz" --field-mode element --width 16 --height 16
has "tfns        2 (cpk)" "cpk for element fields"
expect_rc 0 "--log on a file" "$R" --file "$D/ions.extxyz" --log --width 16 --height 16
has "log, peak" "log range reported"

# --legend: drawn into the image, recorded, replayed bit for bit.
LEG="--scene uniform --n 500 --width 64 --height 64 --threads 1"
expect_rc 0 "legend" "$R" $LEG --legend -o "$D/l.pfm" --save-scene "$D/l.json"
grep -Eq '"legend":[[:space:]]*true' "$D/l.json" && pass "legend recorded" || fail "legend recorded"
expect_rc 0 "legend replay" "$R" --scene-file "$D/l.json" -o "$D/l2.pfm"
cmp -s "$D/l.pfm" "$D/l2.pfm" && pass "legend replay is bit-identical" || fail "legend replay is bit-identical"
expect_rc 0 "no legend" "$R" $LEG -o "$D/l0.pfm"
cmp -s "$D/l.pfm" "$D/l0.pfm" && fail "the legend changes the image" || pass "the legend changes the image"

# Camera: orbit options and their messages.
expect_rc 0 "orbit" "$R" $SMALL --azimuth 30 --elevation -20 --roll 5 --zoom 1.5
expect_rc 2 "bad zoom" "$R" $SMALL --zoom 0
has "--zoom needs a factor in .1e-6, 1e6. (2 = twice as close)" "zoom message"
expect_rc 2 "bad azimuth" "$R" $SMALL --azimuth north
has "--azimuth needs an angle in degrees, got 'north'" "azimuth message"
printf '5\n\nC 0 0 0\nC 1.4 0 0\nO 0 1.4 0\nN 0.7 0.7 1\nC 5000 0 0\n' >"$D/stray.xyz"
expect_rc 0 "outlier left out of the view" "$R" --file "$D/stray.xyz" --width 16 --height 16
has "camera      fitted, 1 far outlier(s) left out of the view" "outlier message"

if [ "$fails" -eq 0 ]; then echo "cli checks: all passed"; exit 0; fi
echo "cli checks: $fails failed"
exit 1
