#!/bin/sh
# rbfview in a virtual X server (Xvfb). A script orbits, changes sigma and
# the colour map, takes a screenshot and saves the scene; rbfrender renders the
# saved scene offline and its PNG must be the same file, byte for byte (and
# differ from the unchanged preset view, so the script really moved things).
# Likewise with lighting, balls, colour by attribute and hidden fields on; a
# file's first view and colour by a file column against rbfrender's render.
# A second session exercises every key, resizing, a trajectory, switching
# files and scenes, and quitting while a frame renders; a bad script is exit 2;
# an orbit with a target error plans once per image size, not per frame.
# usage: test_rbfview.sh RBFVIEW RBFRENDER DATADIR WORKDIR
set -u
V="$1"; R="$2"; DATA="$3"; D="$4"
. "$(dirname "$0")/../tools/cli_lib.sh"
command -v Xvfb >/dev/null 2>&1 || { echo "Xvfb missing: run tools/scripts/setup.sh"; exit 1; }
# One virtual X server for the whole test, on a free display (-displayfd), so
# that parallel tests do not collide (xvfb-run's clean-up also failed now and
# then when a session exited at once). -noreset: by default the server resets when
# its last client leaves, and a session started during that reset (seen under load)
# finds no display.
Xvfb -displayfd 3 -screen 0 800x600x24 -nolisten tcp -noreset 3>"$D/display" 2>"$D/xvfb.log" &
XPID=$!
trap 'kill $XPID 2>/dev/null' EXIT
i=0
while [ ! -s "$D/display" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
[ -s "$D/display" ] || { echo "Xvfb did not start"; cat "$D/xvfb.log"; exit 1; }
DISPLAY=":$(cat "$D/display")"; export DISPLAY
run_view() { "$V" "$@"; }
# same A B NAME / differ A B NAME: the two files are (not) identical, byte for byte
same() { if cmp -s "$1" "$2"; then pass "$3"; else fail "$3"; fi; }
differ() { if cmp -s "$1" "$2"; then fail "$3"; else pass "$3"; fi; }
SMALL="--scene clustered --n 20000 --width 160 --height 120 --threads 2"

expect_rc 0 "help" "$V" --help
has "--script" "help lists --script"
expect_rc 2 "unknown option" "$V" --bogus 1
expect_rc 2 "bad sigma" "$V" --sigma x

cat >"$D/orbit.txt" <<'S'
# orbit, change sigma and the colour map, then record
wait
drag 40 15
wheel 1
set sigma 2.5
key c
wait
screenshot DIR/shot.png
save-scene DIR/scene.json
window-shot DIR/window.png
spin 300
quit
S
sed -i "s|DIR|$D|g" "$D/orbit.txt"
expect_rc 0 "scripted session" run_view $SMALL --script "$D/orbit.txt"
has "wrote" "screenshot written"
has "window.png (window)" "window capture written"
has "frames while moving" "spin reports the frames while moving"
grep -q '"sigma":[[:space:]]*2.5' "$D/scene.json" && pass "saved sigma 2.5" || fail "saved sigma 2.5"
expect_rc 0 "offline render of the saved scene" "$R" --scene-file "$D/scene.json" -o "$D/ref.png"
same "$D/shot.png" "$D/ref.png" "screenshot = rbfrender of the saved scene"
expect_rc 0 "preset render" "$R" $SMALL -o "$D/preset.png"
differ "$D/shot.png" "$D/preset.png" "the script changed the view"

# Lighting, balls, colour by attribute and a hidden field (keys l, g, v, F1) on
# the two-field nanosphere: the saved scene records them all, and rbfrender's
# offline render of it is the screenshot, byte for byte.
cat >"$D/features.txt" <<'S'
wait
drag 25 -10
key l
key g
key v
key F1
wait
screenshot DIR/features.png
save-scene DIR/features.json
key F2
wait
screenshot DIR/balls.png
save-scene DIR/balls.json
quit
S
sed -i "s|DIR|$D|g" "$D/features.txt"
NANO="--scene nanosphere --n 3000 --width 120 --height 96 --threads 2"
expect_rc 0 "lighting, spheres, colour by x, field 0 hidden" run_view $NANO --script "$D/features.txt"
for key in '"lighting":[[:space:]]*true' '"sphere_scale":[[:space:]]*0.5' '"source":[[:space:]]*"x"' \
           '"visible_fields":[[:space:]]*\[[[:space:]]*1[[:space:]]*\]'; do
  grep -Eq "$key" "$D/features.json" && pass "saved $key" || fail "saved $key"
done
expect_rc 0 "offline render of the features scene" "$R" --scene-file "$D/features.json" -o "$D/features_ref.png"
same "$D/features.png" "$D/features_ref.png" "features screenshot = rbfrender of its scene"
expect_rc 0 "the same without the features" "$R" $NANO -o "$D/nano.png"
differ "$D/features.png" "$D/nano.png" "the features change the image"
# every field hidden: the classic ball rendering (transparent volume)
expect_rc 0 "offline render of the balls-only scene" "$R" --scene-file "$D/balls.json" -o "$D/balls_ref.png"
same "$D/balls.png" "$D/balls_ref.png" "balls-only screenshot = rbfrender of its scene"
differ "$D/balls.png" "$D/features.png" "hiding the last field changes the image"

# A trajectory: the second frame of a LAMMPS dump, replayed by rbfrender.
printf 'wait\nnext\nwait\nscreenshot %s/traj.png\nsave-scene %s/traj.json\nquit\n' "$D" "$D" >"$D/traj.txt"
expect_rc 0 "trajectory: next frame" run_view --file "$DATA/si8.lammpstrj" --width 96 --height 64 \
  --threads 2 --script "$D/traj.txt"
grep -q '"frame":[[:space:]]*1' "$D/traj.json" && pass "saved frame 1" || fail "saved frame 1"
expect_rc 0 "offline render of the saved frame" "$R" --scene-file "$D/traj.json" -o "$D/traj_ref.png"
same "$D/traj.png" "$D/traj_ref.png" "frame 1 screenshot = rbfrender of its scene"

# rbfview opens saved scenes as rbfrender renders them: the frame and read
# options of a file, and the analysis features.
printf 'wait\nscreenshot %s/reopen_traj.png\nquit\n' "$D" >"$D/reopen_traj.txt"
expect_rc 0 "rbfview --scene-file of frame 1" run_view --scene-file "$D/traj.json" --script "$D/reopen_traj.txt"
same "$D/reopen_traj.png" "$D/traj_ref.png" "rbfview of the saved frame-1 scene = rbfrender of it"
printf 'wait\nscreenshot %s/reopen_features.png\nquit\n' "$D" >"$D/reopen_features.txt"
expect_rc 0 "rbfview --scene-file of the features scene" run_view --scene-file "$D/features.json" \
  --script "$D/reopen_features.txt"
same "$D/reopen_features.png" "$D/features_ref.png" "rbfview of the saved features scene = rbfrender of it"

# A file's first view is rbfrender's default render of it: transfer functions
# from the data (per-field ranges, CPK colours of the elements), the same code.
printf 'wait\nscreenshot %s/first.png\nquit\n' "$D" >"$D/first.txt"
expect_rc 0 "first view of a PDB file" run_view --file "$DATA/charmm_adk.pdb" --width 96 --height 64 \
  --threads 2 --script "$D/first.txt"
expect_rc 0 "rbfrender's default render of it" "$R" --file "$DATA/charmm_adk.pdb" --width 96 \
  --height 64 --threads 2 -o "$D/first_ref.png"
same "$D/first.png" "$D/first_ref.png" "first view of a file = rbfrender's default render of it"

# Colour by a file column (a LAMMPS dump's charges q) through a scene file.
expect_rc 0 "rbfrender --color-by q" "$R" --file "$DATA/mass_q_elem.lammpstrj" --color-by q \
  --width 96 --height 64 --threads 2 --save-scene "$D/q.json" -o "$D/q_ref.png"
expect_rc 0 "rbfrender --color-by mass" "$R" --file "$DATA/mass_q_elem.lammpstrj" --color-by mass \
  --width 96 --height 64 --threads 2 -o "$D/mass_ref.png"
differ "$D/q_ref.png" "$D/mass_ref.png" "the column coloured by changes the image"
printf 'wait\nscreenshot %s/q.png\nquit\n' "$D" >"$D/q.txt"
expect_rc 0 "rbfview of a scene colouring by column q" run_view --scene-file "$D/q.json" --script "$D/q.txt"
same "$D/q.png" "$D/q_ref.png" "rbfview colours by the file's column q as rbfrender does"

cat >"$D/stress.txt" <<S
key s
key S
key k
key K
key d
key D
key a
key A
key o
key O
key 1
key 2
key 3
key 4
key c
key F1
key F1
key v
key v
key b
key l
key g
key l
key g
key r
key h
key h
pan 10 -5
wheel -2
resize 200 150
wait
screenshot $D/resized.pfm
resize 120 90
open $DATA/si8.lammpstrj
wait
frame 1
wait
prev
scene nanosphere 3000
set isa scalar
wait
resize 640 480
drag 30 0
sleep 30
quit
S
expect_rc 0 "every key, resize, trajectory, switch files, quit mid-render" run_view \
  $SMALL --script "$D/stress.txt"
[ -s "$D/resized.pfm" ] && pass "screenshot after resize" || fail "screenshot after resize"

printf 'open %s/si8.lammpstrj\nframe 5\nquit\n' "$DATA" >"$D/badframe.txt"
expect_rc 2 "no such frame" run_view $SMALL --script "$D/badframe.txt"
has "no such frame" "message names the problem"
printf 'wiggle 3\n' >"$D/bad.txt"
expect_rc 2 "unknown action" run_view $SMALL --script "$D/bad.txt"
has "bad.txt:1" "message names the line"

# set NAME VALUE goes through the library's table: its range refuses a value
# the command line refuses too, and a key the old list lacked is accepted.
printf 'set sigma -1\nquit\n' >"$D/badsigma.txt"
expect_rc 2 "set sigma -1" run_view $SMALL --script "$D/badsigma.txt"
has "must be in (0, 1000\]" "set sigma -1: the library's range"
printf 'set kernel smooth\nset buffer_len 64\nset opacity 0.5\nscreenshot %s\nquit\n' "$D/setkeys.png" >"$D/setkeys.txt"
expect_rc 0 "set kernel, buffer_len, opacity" run_view $SMALL --script "$D/setkeys.txt"
[ -s "$D/setkeys.png" ] && pass "set keys: screenshot written" || fail "set keys: screenshot written"
expect_rc 2 "--sigma 2000" "$V" $SMALL --sigma 2000
has "must be in (0, 1000\]" "rbfview --sigma 2000: the library's range"

# --target-error while orbiting: a plan per image size (the full frame and the coarse
# ones shown while moving), kept while rbf_error_plan_still_valid holds; six orbit
# steps, each refined to the full frame, would plan at least six times without it
printf 'wait\ndrag 20 0\nwait\ndrag 20 0\nwait\ndrag 20 0\nwait\ndrag 20 0\nwait\ndrag 20 0\nwait\ndrag 20 0\nwait\nspin 1\nwait\nquit\n' >"$D/target_orbit.txt"
expect_rc 0 "orbit with --target-error" run_view --scene clustered --n 2000 --width 96 \
  --height 96 --threads 2 --target-error 1e-2 --script "$D/target_orbit.txt"
plans=$(sed -n 's/^spin  *\([0-9]*\) plan(s) for the target error.*/\1/p' "$D/out.txt")
if [ -n "$plans" ] && [ "$plans" -ge 1 ] && [ "$plans" -lt 6 ]; then
  pass "orbit with --target-error: $plans plan(s) for six orbit steps"
else
  fail "orbit with --target-error: plans '$plans'"; cat "$D/out.txt"
fi

# window-shot waits for its own frame: the actions after it (lighting, sigma) do not
# reach the capture, which is then the file a script ending at it writes; the overlay
# is hidden (key h), as its FPS and timing lines differ from run to run.
printf 'wait\nkey h\nwait\nwindow-shot %s/ws_alone.png\nquit\n' "$D" >"$D/ws1.txt"
printf 'wait\nkey h\nwait\nwindow-shot %s/ws_then.png\nkey l\nset sigma 3\nwait\nwindow-shot %s/ws_lit.png\nquit\n' "$D" "$D" >"$D/ws2.txt"
expect_rc 0 "window-shot alone" run_view $SMALL --script "$D/ws1.txt"
expect_rc 0 "window-shot, then more actions" run_view $SMALL --script "$D/ws2.txt"
cp "$D/ws_then.png" "$D/ws_then1.png"
expect_rc 0 "window-shot, then more actions (again)" run_view $SMALL --script "$D/ws2.txt"
same "$D/ws_alone.png" "$D/ws_then.png" "window-shot shows its own frame, not the later actions'"
same "$D/ws_then1.png" "$D/ws_then.png" "two runs of one script: the same window-shot bytes"
differ "$D/ws_then.png" "$D/ws_lit.png" "the later window-shot shows the lit view"

# The overlay names the fields by element (water: H is field 1, O field 2), not by number
# alone; rbfview prints the overlay's lines (but the timings) with each window-shot. A
# setting changed after a window-shot is not in it (the old race: SIGMA 3 in the first).
printf 'wait\nwindow-shot %s/names.png\nset sigma 3\nkey F2\nwait\nwindow-shot %s/names2.png\nquit\n' "$D" "$D" >"$D/names.txt"
expect_rc 0 "overlay of water" run_view --file "$DATA/water.pdb" --width 160 --height 120 --threads 2 --script "$D/names.txt"
has "FIELDS 1 H+  2 O+" "the overlay names H and O"
has "FIELDS 1 H+  2 O-" "and says which is hidden"
sed -n '/names.png/,/names2.png/p' "$D/out.txt" | grep -q "SIGMA 2 " && pass "the first window-shot's overlay has the sigma of its own frame" || { fail "window-shot's overlay has a later sigma"; cat "$D/out.txt"; }
sed -n '/names2.png/,$p' "$D/out.txt" | grep -q "SIGMA 3 " && pass "the second has the new sigma" || fail "second window-shot: no SIGMA 3"

if [ "$fails" -eq 0 ]; then echo "rbfview: all passed"; exit 0; fi
echo "rbfview: $fails failed"
exit 1
