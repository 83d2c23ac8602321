#!/bin/sh
# rbfrender --all-frames: every frame of a multi-frame file to numbered images
# with one camera and one transfer function (a frame rendered alone from the
# saved scene of the run, with --frame, is bit-identical), per-frame BVH and
# render times, an MP4 when ffmpeg is installed (skipped otherwise).
# usage: test_trajectory_cli.sh PATH/TO/rbfrender WORKDIR
set -u
R="$1"
D="$2"
. "$(dirname "$0")/cli_lib.sh"
TINY="--width 40 --height 30 --threads 2"

# Three frames of extended XYZ; the molecule drifts and stretches.
for s in 0.0 0.6 1.5; do
  cat <<XYZ
4
Properties=species:S:1:pos:R:3
C 0.0 0.0 0.0
O 1.4 $s 0.0
N 0.0 1.4 0.0
C 1.4 1.4 $s
XYZ
done >"$D/t.extxyz"

expect_rc 0 "all frames" "$R" --file "$D/t.extxyz" --all-frames $TINY -o "$D/f.pfm" \
  --save-scene "$D/t.json"
has "trajectory  frames 0-2 of 3" "counts the frames"
has "bvh quality low" "rebuilds with the fast BVH quality"
has "frame 2     4 particles, bvh" "per-frame BVH and render times"
has "frames      3: bvh median" "summary of the times"
for f in 0000 0001 0002; do
  [ -s "$D/f_$f.pfm" ] && pass "wrote f_$f.pfm" || fail "wrote f_$f.pfm"
done
cmp -s "$D/f_0000.pfm" "$D/f_0002.pfm" && fail "frames differ" || pass "frames differ"

# Frame 2 alone with the run's camera and transfer functions: the same image.
expect_rc 0 "frame 2 alone" "$R" --scene-file "$D/t.json" --frame 2 --bvh-quality low -o "$D/alone.pfm"
cmp -s "$D/alone.pfm" "$D/f_0002.pfm" && pass "one camera and transfer function for all frames" ||
  fail "one camera and transfer function for all frames"
# ... whereas fitting frame 2 on its own gives another camera
expect_rc 0 "frame 2 fitted alone" "$R" --file "$D/t.extxyz" --frame 2 --bvh-quality low $TINY -o "$D/fit.pfm"
cmp -s "$D/fit.pfm" "$D/f_0002.pfm" && fail "a refit would move the camera" || pass "a refit would move the camera"

# The saved scene records the trajectory: replaying it renders the same frames.
grep -q '"trajectory"' "$D/t.json" && pass "scene file records the trajectory" || fail "no trajectory key"
for f in 0000 0001 0002; do cp "$D/f_$f.pfm" "$D/orig_$f.pfm"; rm -f "$D/f_$f.pfm"; done
expect_rc 0 "replay the trajectory" "$R" --scene-file "$D/t.json"
has "trajectory  frames 0-2 of 3" "the replay renders every frame"
for f in 0000 0001 0002; do
  cmp -s "$D/f_$f.pfm" "$D/orig_$f.pfm" && pass "replayed frame $f is bit for bit" || fail "replayed frame $f differs"
done

# A range of frames: numbered as the frames, camera and colours from its first.
expect_rc 0 "frame range" "$R" --file "$D/t.extxyz" --frame-range 1:2 $TINY -o "$D/r.pfm" --save-scene "$D/r.json"
has "trajectory  frames 1-2 of 3" "renders frames 1 and 2"
[ -s "$D/r_0001.pfm" ] && [ -s "$D/r_0002.pfm" ] && [ ! -e "$D/r_0000.pfm" ] &&
  pass "images keep the frame numbers" || fail "images of the range"
expect_rc 0 "frame 1 fitted alone" "$R" --file "$D/t.extxyz" --frame 1 --bvh-quality low $TINY -o "$D/one.pfm"
cmp -s "$D/one.pfm" "$D/r_0001.pfm" && pass "the range's camera is its first frame's" ||
  fail "the range's camera is its first frame's"
grep -q '"first":[[:space:]]*1,' "$D/r.json" && grep -q '"last":[[:space:]]*2,' "$D/r.json" && pass "scene file records 1..2" ||
  fail "scene file range"
expect_rc 0 "frame range to the end" "$R" --file "$D/t.extxyz" --frame-range 2: $TINY
has "trajectory  frames 2-2 of 3" "A: runs to the end"
expect_rc 2 "range past the end" "$R" --file "$D/t.extxyz" --frame-range 5:9 $TINY
has "frames count from 0" "says frames count from 0"
expect_rc 2 "bad range" "$R" --file "$D/t.extxyz" --frame-range 2:1 $TINY
has "FIRST <= LAST" "names the form"

# Colour by attribute in a trajectory: every frame over the first frame's range,
# recorded, so one frame from the saved scene matches the run's image.
expect_rc 0 "color-by in a trajectory" "$R" --file "$D/t.extxyz" --all-frames --color-by z $TINY -o "$D/c.pfm" --save-scene "$D/c.json"
cmp -s "$D/c_0002.pfm" "$D/f_0002.pfm" && fail "colour by z changes the image" || pass "colour by z changes the image"
expect_rc 0 "frame 2 of the coloured run alone" "$R" --scene-file "$D/c.json" --frame 2 --bvh-quality low -o "$D/c2.pfm"
cmp -s "$D/c2.pfm" "$D/c_0002.pfm" && pass "frame 2 alone: the same colours" || fail "frame 2 alone: other colours"

# A compressed trajectory: the same frames.
if command -v gzip >/dev/null 2>&1; then
  gzip -c "$D/t.extxyz" >"$D/tz.extxyz.gz"
  expect_rc 0 "gzip trajectory" "$R" --file "$D/tz.extxyz.gz" --format xyz --all-frames $TINY -o "$D/z.pfm"
  cmp -s "$D/z_0002.pfm" "$D/f_0002.pfm" && pass "gzip frames equal the plain ones" ||
    fail "gzip frames equal the plain ones"
fi

expect_rc 2 "--mp4 without --all-frames" "$R" --file "$D/t.extxyz" $TINY -o "$D/m.png" --mp4 "$D/m.mp4"
has "--mp4 needs --all-frames" "--mp4 message"
expect_rc 2 "--all-frames needs a file" "$R" --scene uniform --n 100 --all-frames $TINY
has "need a particle file" "--all-frames message"
if command -v ffmpeg >/dev/null 2>&1; then
  expect_rc 0 "mp4" "$R" --file "$D/t.extxyz" --all-frames $TINY -o "$D/m.png" --mp4 "$D/m.mp4" --fps 10
  [ -s "$D/m.mp4" ] && pass "wrote m.mp4" || fail "wrote m.mp4"
  expect_rc 0 "mp4 of a range" "$R" --file "$D/t.extxyz" --frame-range 1:2 $TINY -o "$D/mr.png" --mp4 "$D/mr.mp4"
  [ -s "$D/mr.mp4" ] && pass "wrote mr.mp4 from frames 1-2" || fail "wrote mr.mp4"
else
  echo "skipped mp4 (ffmpeg is not installed)"
  expect_rc 1 "mp4 without ffmpeg" "$R" --file "$D/t.extxyz" --all-frames $TINY -o "$D/m.png" --mp4 "$D/m.mp4"
  has "ffmpeg is not installed" "mp4 message without ffmpeg"
fi

if [ "$fails" -eq 0 ]; then echo "trajectory cli: all passed"; exit 0; fi
echo "trajectory cli: $fails failed"
exit 1
