#!/bin/sh
# Colour by attribute, complete (issue 22 item 4), against independent truth:
# an opaque region of one attribute value under --color-scale log and symlog
# takes matplotlib's colour map at LogNorm / SymLogNorm of that value (+-1 of
# 8 bits); a magnitude '|v|' equals NumPy's norm of the file's vx, vy, vz (and
# of an h5py-written dataset's rows); a constant column warns; balls coloured
# by the attribute; --save-scene then --scene-file gives byte-identical images.
# usage: test_color_scale_cli.sh RBFRENDER RBFLOAD WORKDIR
set -u
R="$1"; L="$2"; D="$3"
. "$(dirname "$0")/cli_lib.sh"
python3 -c "import numpy, matplotlib" 2>/dev/null || { echo "skipped: no numpy/matplotlib"; exit 0; }

# The region (as python/tests/test_colour_truth.py): the particle at the origin
# carries a, two far ones span the attribute range; extinction 1000 hides the
# background; an orthographic 5x5 image of the centre.
REGION="--range 0:0.001 --opacity 1000 --alpha-ext 1 --dt 0.01 --projection orthographic \
  --eye 0,0,10 --look-at 0,0,0 --up 0,1,0 --ortho-height 0.5 --width 5 --height 5 \
  --threads 1 --no-light --quiet"
region() { # region FILE A LO HI
  printf '3\nProperties=species:S:1:pos:R:3:q:R:1\nC 0 0 0 %s\nC 100 0 0 %s\nC 200 0 0 %s\n' "$2" "$3" "$4" >"$1"
}
centre_is() { # centre_is PNG R G B WHAT: the centre pixel within +-1
  python3 - "$@" <<'PY'
import sys, matplotlib.image, numpy as np
img = matplotlib.image.imread(sys.argv[1])
got = np.rint(255 * img[img.shape[0] // 2, img.shape[1] // 2, :3]).astype(int)
want = np.array([int(v) for v in sys.argv[2:5]])
if np.abs(got - want).max() > 1:
    print(sys.argv[5], "got", got, "want", want); sys.exit(1)
PY
}
mpl() { # mpl NORM A: matplotlib's viridis at NORM(A), 8-bit "R G B"
  python3 -c "
import sys, matplotlib, matplotlib.colors as C
n = eval(sys.argv[1], {'C': C})
print(*matplotlib.colormaps['viridis'](float(n(float(sys.argv[2]))), bytes=True)[:3])" "$1" "$2"
}
# matplotlib's map is a table of 256 colours, colour k for x in [k/256, (k+1)/256);
# the built-in viridis interpolates that table's colours at x = k/255 (within half an
# 8-bit step, lib/io/colormap_tables.h): the values tested are NORM.inverse(k/255), where
# both hold colour k, so that what is compared is the scale (as python/tests/test_colour_truth.py).
at() { # at NORM K: the value NORM maps to K/255
  python3 -c "
import sys, matplotlib.colors as C
n = eval(sys.argv[1], {'C': C})
print('%.9g' % float(n.inverse(int(sys.argv[2]) / 255.0)))" "$1" "$2"
}
KS="0 3 26 64 95 127 128 129 160 191 230 254 255"

# log: the range 1e-2..1e3 from the data, values across five decades
LOGN="C.LogNorm(vmin=0.01, vmax=1000)"
for j in $KS; do
  a=$(at "$LOGN" $j)
  region "$D/l.xyz" "$a" 0.01 1000
  expect_rc 0 "log a=$a" "$R" --file "$D/l.xyz" --color-by q --color-scale log $REGION -o "$D/l.png"
  set -- $(mpl "$LOGN" "$a")
  centre_is "$D/l.png" "$1" "$2" "$3" "log a=$a" && pass "log a=$a is viridis(LogNorm)" || fail "log a=$a colour"
done
# log with --color-range, a value outside it clamps as matplotlib's clip does
a=$(at "C.LogNorm(vmin=0.1, vmax=100)" 181)
region "$D/l.xyz" "$a" 0.01 1000
expect_rc 0 "log range" "$R" --file "$D/l.xyz" --color-by q --color-scale log --color-range 0.1:100 $REGION -o "$D/lr.png"
set -- $(mpl "C.LogNorm(vmin=0.1, vmax=100)" "$a")
centre_is "$D/lr.png" "$1" "$2" "$3" "log 0.1:100" && pass "log --color-range" || fail "log --color-range"
# symlog: threshold 1 (given) and the default 1/100 of the largest |end| (10)
S1="C.SymLogNorm(linthresh=1, vmin=-1000, vmax=1000, base=10)"
S10="C.SymLogNorm(linthresh=10, vmin=-1000, vmax=1000, base=10)"
for j in $KS; do
  a=$(at "$S1" $j)
  region "$D/s.xyz" "$a" -1000 1000
  expect_rc 0 "symlog a=$a" "$R" --file "$D/s.xyz" --color-by q --color-scale symlog --color-linthresh 1 $REGION -o "$D/s.png"
  set -- $(mpl "$S1" "$a")
  centre_is "$D/s.png" "$1" "$2" "$3" "symlog a=$a" && pass "symlog a=$a is viridis(SymLogNorm)" || fail "symlog a=$a colour"
  a=$(at "$S10" $j)
  region "$D/s.xyz" "$a" -1000 1000
  expect_rc 0 "symlog default threshold a=$a" "$R" --file "$D/s.xyz" --color-by q --color-scale symlog $REGION -o "$D/s10.png"
  set -- $(mpl "$S10" "$a")
  centre_is "$D/s10.png" "$1" "$2" "$3" "symlog default a=$a" && pass "symlog default threshold 10, a=$a" || fail "symlog default a=$a"
done
# log of a value <= 0: the low end's colour, said on stderr; a range <= 0 refused
region "$D/n.xyz" -5 0.01 1000
"$R" --file "$D/n.xyz" --color-by q --color-scale log $REGION -o "$D/n.png" 2>"$D/n.err"
grep -q "1 of 3 values are <= 0" "$D/n.err" && pass "log: values <= 0 are counted on stderr" || { fail "log: no warning"; cat "$D/n.err"; }
set -- $(mpl "C.LogNorm(vmin=0.01, vmax=1000)" 0.01)
centre_is "$D/n.png" "$1" "$2" "$3" "log of -5" && pass "log: -5 takes the low end's colour" || fail "log of -5"
expect_rc 2 "log with a range from 0" "$R" --file "$D/n.xyz" --color-by q --color-scale log --color-range 0:10 $REGION -o "$D/x.png"
has "low end must be > 0" "says why"
region "$D/z.xyz" -5 -1 0
expect_rc 2 "log of a column with nothing > 0" "$R" --file "$D/z.xyz" --color-by q --color-scale log $REGION -o "$D/x.png"
has "no value is > 0" "says why"
expect_rc 2 "bad scale" "$R" --file "$D/z.xyz" --color-by q --color-scale ln $REGION -o "$D/x.png"
has "expected linear, log or symlog" "lists the scales"
expect_rc 2 "bad threshold" "$R" --file "$D/z.xyz" --color-by q --color-scale symlog --color-linthresh 0 $REGION -o "$D/x.png"
expect_rc 2 "--color-scale without --color-by" "$R" --file "$D/z.xyz" --color-scale log $REGION -o "$D/x.png"
has "no effect without --color-by" "says why"

# A constant column: one line on stderr, the map's middle colour.
region "$D/c.xyz" 4 4 4
"$R" --file "$D/c.xyz" --color-by q $REGION -o "$D/c.png" 2>"$D/c.err"
grep -q "warning: --color-by 'q' is 4 for every particle" "$D/c.err" && pass "a constant column warns" || { fail "constant: no warning"; cat "$D/c.err"; }
set -- $(mpl "C.Normalize(vmin=3.5, vmax=4.5)" 4)
centre_is "$D/c.png" "$1" "$2" "$3" "constant" && pass "a constant column is the map's middle" || fail "constant colour"

# |v| of a LAMMPS dump: NumPy's norm of vx, vy, vz (rbfload's range, and the
# colour of a region of one speed); '|vx,vy,vz|' is the same.
# Column s of the dump is NumPy's norm of the float32 components (the reader's
# floats), rounded to float32 and written exactly: '|v|' must image as s does.
python3 - "$D/v.lammpstrj" <<'PY'
import sys, numpy as np
rng = np.random.default_rng(7)
n = 40
x = rng.uniform(0, 10, (n, 3)); v = rng.normal(0, 3, (n, 3)).astype(np.float32)
v[0] = (3, 4, 12)  # |v| = 13
with open(sys.argv[1], "w") as f:
    for step in (0, 1):
        w = v.copy(); w[:, 0] *= np.float32(1 + step)
        s = np.linalg.norm(w.astype(np.float64), axis=1).astype(np.float32)
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n")
        f.write("ITEM: ATOMS id type x y z vx vy vz s\n")
        for i in range(n):
            f.write(f"{i + 1} 1 {x[i, 0]:.6f} {x[i, 1]:.6f} {x[i, 2]:.6f} "
                    f"{w[i, 0]:.9g} {w[i, 1]:.9g} {w[i, 2]:.9g} {s[i]:.9g}\n")
PY
python3 - "$D/v.lammpstrj" >"$D/v.want" <<'PY'
import sys, numpy as np
rows = [l.split() for l in open(sys.argv[1])]
i = [k for k, r in enumerate(rows) if r[:2] == ["ITEM:", "ATOMS"]][0] + 1
a = np.array([[float(c) for c in r[5:8]] for r in rows[i:i + 40]], dtype=np.float32)  # frame 0
s = np.linalg.norm(a.astype(np.float64), axis=1)
print(s.min(), s.max())
PY
for spell in '|v|' '|vx,vy,vz|'; do
  expect_rc 0 "rbfload $spell" "$L" "$D/v.lammpstrj" --attribute-column "$spell"
  python3 - "$D/out.txt" "$D/v.want" <<'PY' && pass "$spell range is NumPy's norm" || fail "$spell range"
import sys
got = [l.split() for l in open(sys.argv[1]) if l.startswith("attribute")][0]
lo, hi = float(got[1]), float(got[3])
want = [float(t) for t in open(sys.argv[2]).read().split()]
ok = abs(lo - want[0]) <= 1e-5 * want[0] and abs(hi - want[1]) <= 1e-5 * want[1]
print(got, want) if not ok else None
sys.exit(0 if ok else 1)
PY
done
printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n0 300\n0 1\n0 1\nITEM: ATOMS id type x y z vx vy vz\n1 1 0 0 0 3 4 12\n2 1 100 0 0 0 0 0\n3 1 200 0 0 20 0 0\n' >"$D/r.lammpstrj"
expect_rc 0 "color-by |v| region" "$R" --file "$D/r.lammpstrj" --radius 1 --color-by '|v|' $REGION -o "$D/v.png"
set -- $(mpl "C.Normalize(vmin=0, vmax=20)" 13)
centre_is "$D/v.png" "$1" "$2" "$3" "|v| = 13" && pass "|(3,4,12)| colours as 13 of 0..20" || fail "|v| colour"
expect_rc 2 "a magnitude of missing columns" "$R" --file "$D/r.lammpstrj" --color-by '|w|' $REGION -o "$D/x.png"
has "no attribute column 'wx'" "names the first component"
expect_rc 2 "a malformed magnitude" "$R" --file "$D/r.lammpstrj" --color-by '|vx,,vz|' $REGION -o "$D/x.png"
has "a magnitude is" "says the syntax"
# '|v|' images as the column s, one frame and every frame of a trajectory
VT="--radius 0.8 --width 32 --height 32 --threads 1 --quiet"
expect_rc 0 "|v| frame 1" "$R" --file "$D/v.lammpstrj" --color-by '|v|' --frame 1 $VT -o "$D/v1.pfm"
expect_rc 0 "s frame 1" "$R" --file "$D/v.lammpstrj" --color-by s --frame 1 $VT -o "$D/s1.pfm"
cmp -s "$D/v1.pfm" "$D/s1.pfm" && pass "|v| images as NumPy's norm (frame 1)" || fail "|v| and s images differ"
expect_rc 0 "|v| every frame" "$R" --file "$D/v.lammpstrj" --color-by '|v|' --all-frames $VT -o "$D/vf.pfm"
expect_rc 0 "s every frame" "$R" --file "$D/v.lammpstrj" --color-by s --all-frames $VT -o "$D/sf.pfm"
for k in 0000 0001; do
  cmp -s "$D/vf_$k.pfm" "$D/sf_$k.pfm" && pass "trajectory |v| frame $k is s's" || fail "trajectory |v| frame $k differs from s"
done
cmp -s "$D/vf_0000.pfm" "$D/vf_0001.pfm" && fail "frames 0 and 1 alike (vx doubled)" || pass "frames 0 and 1 differ"
# an HDF5 vector dataset: '|Velocities|' is the norm of its rows (h5py's)
if python3 -c "import h5py" 2>/dev/null; then
  python3 - "$D/snap.hdf5" >"$D/h.want" <<'PY'
import sys, h5py, numpy as np
rng = np.random.default_rng(3)
with h5py.File(sys.argv[1], "w") as f:
    g = f.create_group("PartType0")
    g["Coordinates"] = rng.uniform(0, 10, (30, 3))
    g["SmoothingLength"] = np.full(30, 1.0)
    v = rng.normal(0, 5, (30, 3)).astype(np.float32)
    g["Velocities"] = v
s = np.linalg.norm(v.astype(np.float64), axis=1)
print(s.min(), s.max())
PY
  expect_rc 0 "rbfload |Velocities|" "$L" "$D/snap.hdf5" --attribute-column '|Velocities|'
  python3 - "$D/out.txt" "$D/h.want" <<'PY' && pass "|Velocities| range is NumPy's norm" || fail "|Velocities| range"
import sys
got = [l.split() for l in open(sys.argv[1]) if l.startswith("attribute")][0]
want = [float(t) for t in open(sys.argv[2]).read().split()]
sys.exit(0 if abs(float(got[1]) - want[0]) <= 1e-5 * want[0] and abs(float(got[3]) - want[1]) <= 1e-5 * want[1] else 1)
PY
else
  echo "skipped: no h5py (HDF5 magnitude)"
fi

# --save-scene then --scene-file: the same bytes, scale and threshold recorded.
for scale in "log" "symlog --color-linthresh 2" "symlog"; do
  region "$D/s.xyz" 30 -1000 1000
  [ "$scale" = log ] && region "$D/s.xyz" 30 0.01 1000
  expect_rc 0 "save $scale" "$R" --file "$D/s.xyz" --color-by q --color-scale $scale --legend $REGION \
    --width 64 --height 64 -o "$D/a.png" --save-scene "$D/a.json"
  expect_rc 0 "replay $scale" "$R" --scene-file "$D/a.json" --quiet -o "$D/b.png"
  cmp -s "$D/a.png" "$D/b.png" && pass "replay of $scale is byte-identical" || fail "replay of $scale differs"
done
grep -q '"scale":[[:space:]]*"symlog"' "$D/a.json" && pass "scene file says symlog" || { fail "no scale in scene file"; cat "$D/a.json"; }

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
