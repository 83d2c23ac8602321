#!/bin/sh
# --save-scene records every read option (and the colour maps by name) with paths
# relative to the scene file: for each option, a render is saved, the directory
# (data, scene file, image) is moved, and the replay from the moved scene file
# must be bit-identical; the same render without the option must differ (or
# fail), so the option really is recorded and used.
# usage: test_save_scene.sh PATH/TO/rbfrender DATADIR WORKDIR
set -u
R="$1"
DATA="$2"
D="$3"
. "$(dirname "$0")/cli_lib.sh"
TINY="--width 40 --height 32 --threads 2"

mkdir -p "$D/src"
# Two frames of extended XYZ with charge, radius and mass columns; frame 1 is moved.
xyz_frame() { # shift
  cat <<XYZ
5
Properties=species:S:1:pos:R:3:charge:R:1:rad:R:1:masses:R:1
Si 0.0 0.0 0.0 -1.0 0.9 28.1
O  1.6 0.0 0.0  0.5 0.5 16.0
O  0.0 1.6 $1   0.3 0.6 16.0
Si 1.6 1.6 0.0  2.0 1.2 28.1
O  0.8 0.8 1.6  0.7 0.4 16.0
XYZ
}
{ xyz_frame 0.0; xyz_frame 0.9; } >"$D/src/m.extxyz"
printf '3\n\nSi 0 0 0\nQq 1.5 0 0\nO 0 1.5 0\n' >"$D/src/unknown.xyz"
cp "$DATA/snap_gadget.hdf5" "$D/src/snap.hdf5"

n=0
# case NAME FILE OPTIONS...: render with OPTIONS and save, move, replay, compare.
case_opt() {
  cname="$1"; file="$2"; shift 2
  n=$((n + 1))
  w="$D/w$n"; rm -rf "$w" "$w.moved"; mkdir -p "$w"
  cp "$D/src/$file" "$w/"
  expect_rc 0 "$cname: render and save" "$R" --file "$w/$file" "$@" $TINY -o "$w/a.pfm" \
    --save-scene "$w/s.json"
  mv "$w" "$w.moved"
  expect_rc 0 "$cname: replay after moving" "$R" --scene-file "$w.moved/s.json" -o "$w.moved/b.pfm"
  if cmp -s "$w.moved/a.pfm" "$w.moved/b.pfm"; then pass "$cname: replay is bit-identical"
  else fail "$cname: replay is bit-identical"; fi
  # the recorded output path is relative too: a replay without -o writes beside it
  rm -f "$w.moved/a.pfm"
  expect_rc 0 "$cname: replay to the recorded output" "$R" --scene-file "$w.moved/s.json"
  if cmp -s "$w.moved/a.pfm" "$w.moved/b.pfm"; then pass "$cname: recorded output path"
  else fail "$cname: recorded output path"; fi
  # without the option the image differs, or the render fails
  if "$R" --file "$w.moved/$file" $TINY -o "$w.moved/c.pfm" >/dev/null 2>&1 &&
     cmp -s "$w.moved/b.pfm" "$w.moved/c.pfm"; then
    fail "$cname: the option changes the image"
  else
    pass "$cname: the option changes the image"
  fi
}

case_opt "field-mode"   m.extxyz --field-mode one
case_opt "value-column" m.extxyz --value-column charge
case_opt "value-mode"   m.extxyz --value-mode mass
case_opt "radius-column" m.extxyz --radius-column rad
case_opt "radius-mode"  m.extxyz --radius-mode vdw
case_opt "radius"       m.extxyz --radius-mode constant --radius 0.7
case_opt "radius-scale" m.extxyz --radius-scale 0.6
case_opt "frame"        m.extxyz --frame 1
case_opt "unknown-element-ok" unknown.xyz --unknown-element-ok --radius 0.8
case_opt "part-type"    snap.hdf5 --part-type 1
case_opt "colour maps by name" m.extxyz --field-mode element --colormap heat,grey

# The scene file names what was read, by name.
grep -Eq '"field_mode":[[:space:]]*"one"' "$D/w1.moved/s.json" && pass "records field_mode by name" ||
  fail "records field_mode by name"
grep -Eq '"file":[[:space:]]*"m.extxyz"' "$D/w1.moved/s.json" && pass "file path relative to the scene file" ||
  fail "file path relative to the scene file"
grep -Eq '"colormap":[[:space:]]*"heat,grey"' "$D/w$n.moved/s.json" && pass "records the colour maps by name" ||
  fail "records the colour maps by name"

if [ "$fails" -eq 0 ]; then echo "save scene: all passed"; exit 0; fi
echo "save scene: $fails failed"
exit 1
