#!/bin/sh
# rbfrender --target-error at the ends of its range: 1e-6, the documented lower
# bound, is accepted end to end (the library compared the float 1e-6 with the
# double 1e-6 and refused it), the float below it refused by the option check;
# a target the planner cannot reach renders with a warning on stderr naming the
# target and the prediction (printed whatever --quiet says), a reachable one
# warns not; --all-frames plans again only when the plan no longer holds.
# usage: test_target_error_cli.sh PATH/TO/rbfrender WORKDIR
set -u
R="$1"
D="$2"
. "$(dirname "$0")/cli_lib.sh"
TINY="--scene uniform --n 50 --width 8 --height 8 --threads 1"

expect_rc 0 "--target-error 1e-6 accepted" "$R" $TINY --target-error 1e-6 -o "$D/a.png"
has "(target 1e-06)" "--target-error 1e-6: the render line gives the target"
expect_rc 2 "--target-error below 1e-6 refused" "$R" $TINY --target-error 9.99999884e-7
has "--target-error 9.99999884e-07: must be 0 (off) or in \\[1e-06, 1\\]" "below 1e-6: message"

# clustered 1k at 24^2, target 2e-6: float rounding keeps the prediction near 2e-5
# (the planner's floor); the render line's prediction is the independent witness
"$R" --scene clustered --n 1000 --width 24 --height 24 --threads 2 --target-error 2e-6 \
  -o "$D/c.png" >"$D/stdout.txt" 2>"$D/stderr.txt"
rc=$?
[ "$rc" -eq 0 ] && pass "unreachable target: rendered" || fail "unreachable target: exit $rc"
pred=$(sed -n 's/.*predicted max abs error \([0-9.e+-]*\) (target.*/\1/p' "$D/stdout.txt")
if [ -n "$pred" ] && awk -v p="$pred" 'BEGIN { exit !(p > 2e-6) }'; then
  pass "unreachable target: predicted $pred > 2e-6"
  grep -q -- "rbfrender: warning: --target-error 2e-06 cannot be reached: the planner's best settings predict a max abs error of $pred" "$D/stderr.txt" \
    && pass "unreachable target: warning names target and prediction" \
    || { fail "unreachable target: no warning on stderr"; cat "$D/stderr.txt"; }
else
  fail "unreachable target: predicted '$pred' is not above the target"; cat "$D/stdout.txt"
fi
"$R" $TINY --target-error 1e-2 -o "$D/b.png" >"$D/stdout.txt" 2>"$D/stderr.txt"
grep -q "warning" "$D/stderr.txt" && fail "reachable target 1e-2: warned" || pass "reachable target: no warning"

# --all-frames with a target plans once while the plan holds (rbf_error_plan_still_valid):
# MgO's 5 frames keep their box and radii; cell_mda.dcd's 7 atoms spread from frame to
# frame, so each frame plans again and says why
DATA="$(dirname "$0")/../io/data"
mkdir -p "$D/traj"
"$R" --file "$DATA/XDATCAR_mgo" --width 48 --height 40 --threads 2 --all-frames \
  --target-error 1e-2 -o "$D/traj/m.png" >"$D/stdout.txt" 2>&1
grep -q "^plans       1 for 5 frames" "$D/stdout.txt" && pass "MgO trajectory: one plan" \
  || { fail "MgO trajectory: not one plan"; cat "$D/stdout.txt"; }
"$R" --file "$DATA/cell_mda.dcd" --radius 1 --width 48 --height 40 --threads 2 --all-frames \
  --target-error 1e-2 -o "$D/traj/c.png" >"$D/stdout.txt" 2>&1
grep -q "^plans       4 for 4 frames" "$D/stdout.txt" && pass "spreading DCD: a plan per frame" \
  || { fail "spreading DCD: not a plan per frame"; cat "$D/stdout.txt"; }
grep -q "^plan        frame 3: planned again (the scene's extent changed)" "$D/stdout.txt" \
  && pass "spreading DCD: says why it plans again" || fail "spreading DCD: no reason"

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
