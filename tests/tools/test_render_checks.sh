#!/bin/sh
# rbfrender: render values and options without effect refused when the options
# are read (exit 2, before loading: the file named does not even exist), field
# ids checked after loading, distinct colours per LAMMPS type, cpk refused
# without element fields, the projection legend's colours, the render line with
# --target-error, and an HDF5 snapshot's Density as the default value.
# usage: test_render_checks.sh PATH/TO/rbfrender DATADIR WORKDIR
set -u
R="$1"
DATA="$2"
D="$3"
. "$(dirname "$0")/cli_lib.sh"
NOFILE="--file $D/does-not-exist.xyz --width 16 --height 16"
SMALL="--scene uniform --n 500 --width 16 --height 16 --threads 1"

# Refused before loading: exit 2, the message names the option (a load would exit 1).
refused() { # what text option...
  what="$1"; text="$2"; shift 2
  expect_rc 2 "$what refused before loading" "$R" $NOFILE "$@"
  has "$text" "$what: message names it"
  grep -q "does-not-exist" "$D/out.txt" && fail "$what: checked before loading"
}
refused "--sigma -1" "--sigma -1: must be in (0, 1000\] (kernel truncation in radii)" --sigma -1
refused "--dt 0" "--dt 0: must be finite and > 0 (sample spacing along rays)" --dt 0
refused "--kappa 0" "--kappa 0: must be finite and > 0 (global value scale)" --kappa 0
refused "--alpha-ext 2" "--alpha-ext 2:" --alpha-ext 2
refused "--threads 2000" "--threads 2000: must be an integer in \[0, 1024\]" --threads 2000
refused "--spheres 5" "--spheres 5: a ball must lie inside its particle's support: at most --sigma (2)" --spheres 5
refused "--shininess 0" "--shininess" --shininess 0
refused "--colormap in projection" "--colormap has no effect with --mode projection" --mode projection --colormap grey
refused "--light in projection" "--light has no effect with --mode projection" --mode projection --light
refused "--spheres in projection" "--spheres has no effect with --mode projection" --mode projection --spheres 0.5
refused "--adaptive-steps 0.5" "--adaptive-steps 0.5: must be 0 (off) or in \\[1, 10000\\]" --adaptive-steps 0.5
refused "--adaptive-steps 2" "--adaptive-steps 2 has no effect: the step widths are powers of 3" --adaptive-steps 2
refused "--amplitude-tolerance 1" "--amplitude-tolerance 1: must be 0 (off) or in (0, 1)" --amplitude-tolerance 1
refused "--adaptive-steps in projection" "--adaptive-steps has no effect with --mode projection" --mode projection --adaptive-steps 9
refused "--amplitude-tolerance in projection" "--amplitude-tolerance has no effect with --mode projection" --mode projection --amplitude-tolerance 0.01
refused "--color-map without --color-by" "--color-map colours the --color-by quantity" --color-map inferno
expect_rc 0 "--spheres 5 with --sigma 6" "$R" $SMALL --spheres 5 --sigma 6
expect_rc 0 "--color-map with --color-by" "$R" $SMALL --color-by x --color-map inferno

# Field ids: checked after loading, before the BVH; rbfrender prints them.
printf '2\n\nC 0 0 0\nO 1.2 0 0\n' >"$D/co.xyz"
expect_rc 2 "--fields 9 on one field" "$R" --file "$D/co.xyz" --field-mode one --width 16 --height 16 --fields 9
has "--fields 9: the particles have 1 field (0 all)" "--fields message lists the fields"
grep -q "^bvh" "$D/out.txt" && fail "--fields checked before building"
expect_rc 0 "element fields" "$R" --file "$D/co.xyz" --field-mode element --width 16 --height 16
has "field ids   0 C, 1 O" "field ids and names printed"

# cpk colours elements: on a single 'all' field it is an error saying what to do.
expect_rc 2 "--colormap cpk without element fields" "$R" --file "$D/co.xyz" --colormap cpk --width 16 --height 16
has "with --field-mode element" "cpk message suggests --field-mode element"
expect_rc 0 "--colormap cpk with element fields" "$R" --file "$D/co.xyz" --colormap cpk --field-mode element --width 16 --height 16

# --field-mode type: each type its own colour (the saved transfer functions' top colours differ).
expect_rc 0 "types" "$R" --file "$DATA/water_full_ase.data" --field-mode type --width 32 --height 32 \
  --save-scene "$D/t.json" -o "$D/t.png"
has "tfns        2 (category)" "type fields get the category map"
python3 - "$D/t.json" <<'PY' && pass "the two types have different colours" || fail "the two types have different colours"
import json, sys
t = json.load(open(sys.argv[1]))["transfer_functions"]
top = [f["points"][-1]["rgba"][:3] if isinstance(f["points"][-1], dict) else f["points"][-1][1:4] for f in t]
sys.exit(0 if len(top) == 2 and sum(abs(a - b) for a, b in zip(*top)) > 0.3 else 1)
PY

# --mode projection --legend: the bar is the projection's map (inferno: black to
# pale yellow), not the volume's viridis; without --legend the image differs.
P="--scene clustered --n 3000 --width 96 --height 96 --threads 1 --mode projection"
expect_rc 0 "projection legend" "$R" $P --legend -o "$D/pl.pfm"
has "projection  column density" "projection range printed"
expect_rc 0 "projection without legend" "$R" $P -o "$D/p0.pfm"
cmp -s "$D/pl.pfm" "$D/p0.pfm" && fail "the legend is drawn" || pass "the legend is drawn"
python3 - "$D/pl.pfm" "$D/p0.pfm" <<'PY' && pass "legend pixels are the projection map" || fail "legend pixels are the projection map"
import struct, sys
def read(p):
    b = open(p, "rb").read()
    parts = b.split(b"\n", 3)
    w, h = map(int, parts[1].split())
    px = struct.unpack("<%df" % (w * h * 3), parts[3][: w * h * 12])
    return w, h, [px[3 * i: 3 * i + 3] for i in range(w * h)]
w, h, a = read(sys.argv[1])
_, _, b = read(sys.argv[2])
changed = [a[i] for i in range(w * h) if a[i] != b[i]]
near = lambda c, r, tol=0.03: sum(abs(x - y) for x, y in zip(c, r)) < tol
# matplotlib's sRGB end colours, as the linear light the float image holds
lin = lambda c: tuple(v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4 for v in c)
viridis_top, viridis_bottom = lin((0.993248, 0.906157, 0.143936)), lin((0.267004, 0.004874, 0.329415))
top, bottom = lin((0.988362, 0.998364, 0.644924)), lin((0.001462, 0.000466, 0.013866))  # inferno
# the bar's rows sample the map from just above its bottom to its top
ok = (any(near(c, top) for c in changed) and any(near(c, bottom, 0.08) for c in changed)
      and not any(near(c, viridis_top) or near(c, viridis_bottom) for c in changed))
sys.exit(0 if ok else 1)
PY

# --target-error: the render line does not print the default dt and sigma.
expect_rc 0 "--target-error" "$R" $SMALL --target-error 1e-2
has "sigma, dt, alpha_ext, exp chosen (below)" "render line says they are chosen"
grep "^render" "$D/out.txt" | grep -q "dt 0" && fail "render line prints no default dt"
has "^chosen      sigma" "chosen values printed"

# HDF5 snapshots with Density: values default to it, recorded for replay.
expect_rc 0 "hdf5 default values" "$R" --file "$DATA/snap_gadget.hdf5" --width 16 --height 16 \
  --save-scene "$D/h.json"
has "values      the snapshot's Density" "Density is the default value"
grep -Eq '"value_mode":[[:space:]]*"density"' "$D/h.json" && pass "density recorded" || fail "density recorded"
expect_rc 0 "hdf5 --value-mode constant" "$R" --file "$DATA/snap_gadget.hdf5" --width 16 --height 16 --value-mode constant
grep -q "snapshot's Density" "$D/out.txt" && fail "--value-mode constant keeps constant values"
expect_rc 0 "hdf5 --value-mode mass-density" "$R" --file "$DATA/snap_gadget.hdf5" --width 16 --height 16 --value-mode mass-density

# The default BVH quality, named, builds the default tree (the tools once
# defaulted the leaf size to 8 where the library's default is 32).
bvh_line() { "$R" --scene clustered --n 20000 --width 16 --height 16 "$@" | grep "^bvh" | sed 's/.*ms build, //'; }
a=$(bvh_line); b=$(bvh_line --bvh-quality medium); c=$(bvh_line --leaf-size 32)
[ -n "$a" ] && [ "$a" = "$b" ] && [ "$a" = "$c" ] && pass "--bvh-quality medium is the default tree" \
  || fail "--bvh-quality medium is the default tree ('$a' / '$b' / '$c')"

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "all passed"
