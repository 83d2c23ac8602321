#!/bin/sh
# Smoke test of rbfbench's command line (not a timing test: nothing here
# asserts on speed). Usage: test_rbfbench_cli.sh PATH/TO/rbfbench
# Checks: --help exits 0; bad options exit 2 with a usage message; a tiny run
# of every supported backend exits 0 and writes a table, JSON and CSV; a tiny
# sweep runs; --variant-cases times the variants it names on each backend;
# --subset refuses N outside [1, n] and keeps N particles; a --scene-file's
# scene, camera and render parameters reach the bench, the command line
# overrides them, and what the bench does not time is refused naming the key.
set -u
BENCH=${1:?usage: test_rbfbench_cli.sh PATH/TO/rbfbench}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$BENCH" --help > "$TMP/help" || fail "--help exit status"
grep -q '^usage: rbfbench' "$TMP/help" || fail "--help text"

for bad in "--bogus" "--n" "--n 0" "--frames 0" "--backends foo" "--sweep nope" \
           "--values 1" "--dt -1" "--alpha-ext 2" "--preset nope" "--exp slow" "stray" \
           "--kernel nope" "--baseline grid" "--grid-spacing 0.1" "--converged 0,2" \
           "--variant-cases nope" "--variant-cases lean,,lighting" "--subset 0" \
           "--subset many"; do
    # shellcheck disable=SC2086
    "$BENCH" $bad > /dev/null 2> "$TMP/err"
    rc=$?
    [ "$rc" -eq 2 ] || fail "'$bad' exited $rc, not 2"
    grep -q 'usage: rbfbench' "$TMP/err" || fail "'$bad' printed no usage"
done

SMALL="--scene clustered --n 2000 --width 40 --height 32 --frames 1 --kernel-seconds 0.01 \
--error-size 24 --no-progress"
# shellcheck disable=SC2086
"$BENCH" $SMALL --json "$TMP/r.json" --csv "$TMP/r.csv" > "$TMP/table" \
    || fail "small run exit status"
grep -q '^backend ' "$TMP/table" || fail "no table"
grep -q '^scalar ' "$TMP/table" || fail "no scalar row"
grep -q 'PSNR' "$TMP/table" || fail "no error table"
grep -q '"results"' "$TMP/r.json" || fail "no JSON results"
[ "$(wc -l < "$TMP/r.csv")" -ge 2 ] || fail "CSV has no rows"
if command -v python3 > /dev/null; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["results"]' \
        "$TMP/r.json" || fail "JSON does not parse"
fi
# shellcheck disable=SC2086
"$BENCH" $SMALL --sweep buffer-len --values 8,32 --backends scalar --csv - > "$TMP/s.csv" \
    2> /dev/null || fail "sweep exit status"
[ "$(wc -l < "$TMP/s.csv")" -eq 3 ] || fail "sweep CSV rows"
# shellcheck disable=SC2086
"$BENCH" $SMALL --sweep dt --values 0.01,0.02 --backends scalar --quiet --json - \
    > "$TMP/d.json" 2> /dev/null || fail "dt sweep exit status"
grep -q '"error_converged"' "$TMP/d.json" || fail "dt sweep has no converged error"
# shellcheck disable=SC2086
"$BENCH" $SMALL --backends scalar --converged 0.005 --baseline grid --grid-spacing 0.05,0.03 \
    --quiet --json - > "$TMP/g.json" 2> /dev/null || fail "grid baseline exit status"
if command -v python3 > /dev/null; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); g=d["grid_baseline"]
assert len(g) == 2 and g[0]["error"]["rmse"] > 0 and "error_converged" in d["results"][0]' \
        "$TMP/g.json" || fail "grid baseline JSON"
fi
# shellcheck disable=SC2086
"$BENCH" $SMALL --variant-cases lean,lighting --backends scalar,sse > "$TMP/v" \
    || fail "--variant-cases exit status"
for row in '^scalar +lean ' '^scalar +lighting ' '^sse +lean ' '^sse +lighting '; do
    grep -Eq "$row" "$TMP/v" || fail "--variant-cases: no row matching '$row'"
done
! grep -q 'attribute' "$TMP/v" || fail "--variant-cases ran a variant not asked for"
# --subset: more than the scene has is refused naming the option; a subset runs
# and the JSON says of how many.
"$BENCH" --scene clustered --n 2000 --subset 2001 --no-progress > /dev/null 2> "$TMP/err"
rc=$?
[ "$rc" -eq 2 ] || fail "--subset 2001 of 2000 exited $rc, not 2"
grep -q -- '--subset 2001 is more than the 2000 particles' "$TMP/err" \
    || fail "--subset 2001 of 2000: message does not name --subset"
# shellcheck disable=SC2086
"$BENCH" $SMALL --subset 500 --backends scalar --no-error --quiet --json - > "$TMP/sub.json" \
    2> /dev/null || fail "--subset 500 exit status"
grep -q '"n": 500,' "$TMP/sub.json" || fail "--subset 500: scene n is not 500"
grep -q '"subset_of": 2000' "$TMP/sub.json" || fail "--subset 500: no subset_of 2000"
# --target-error: the plan, its pilots and what planning took (positive times,
# the CPU time within what two threads can spend in the wall time).
# shellcheck disable=SC2086
"$BENCH" $SMALL --target-error 0.05 --backends scalar --no-error --quiet --json - \
    > "$TMP/t.json" 2> /dev/null || fail "--target-error exit status"
if command -v python3 > /dev/null 2>&1; then
    python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["target"]
assert t["pilot_renders"] >= 2 and t["plan_ms"] > 0 and t["plan_cpu_ms"] >= 0, t
assert t["plan_cpu_ms"] <= 2 * t["plan_ms"] + 20, t' "$TMP/t.json" \
        || fail "--target-error JSON: target has no plan timing"
fi
# --scene-file: the scene file's layer lies over the scene's preset, the
# command line's over the scene file (rbfrender's layering).
cat > "$TMP/scene.json" << 'EOF'
{ "version": 1,
  "scene": { "generator": "uniform", "n": 1500, "seed": 3, "leaf_size": 8 },
  "camera": { "eye": [0.5, 0.5, 3], "look_at": [0.5, 0.5, 0.5], "up": [0, 1, 0], "fovy": 30 },
  "render": { "width": 36, "height": 28, "sigma": 2.5, "dt": 0.02 } }
EOF
"$BENCH" --scene-file "$TMP/scene.json" --frames 1 --kernel-seconds 0.01 --backends scalar \
    --no-error --no-progress --quiet --json - > "$TMP/sf.json" 2> "$TMP/err" \
    || { cat "$TMP/err" >&2; fail "--scene-file exit status"; }
"$BENCH" --scene-file "$TMP/scene.json" --sigma 3 --n 1200 --width 30 --dt 0.03 --frames 1 \
    --kernel-seconds 0.01 --backends scalar --no-error --no-progress --quiet --json - \
    > "$TMP/sf2.json" 2> /dev/null || fail "--scene-file with options: exit status"
if command -v python3 > /dev/null 2>&1; then
    python3 -c 'import json,sys
d = json.load(open(sys.argv[1])); s, p, c = d["scene"], d["params"], d["camera"]
assert (s["name"], s["n"], s["seed"], s["leaf_size"]) == ("uniform", 1500, 3, 8), s
assert (p["width"], p["height"], p["sigma"], p["dt_source"]) == (36, 28, 2.5, "scene file"), p
assert abs(p["dt"] - 0.02) < 1e-8 and d["results"][0]["sigma"] == 2.5, p
assert c["eye"] == [0.5, 0.5, 3] and c["fovy_degrees"] == 30, c
d = json.load(open(sys.argv[2])); s, p = d["scene"], d["params"]
assert (s["name"], s["n"], s["seed"], s["leaf_size"]) == ("uniform", 1200, 3, 8), s
assert (p["width"], p["height"], p["sigma"], p["dt_source"]) == (30, 28, 3, "--dt"), p
assert abs(p["dt"] - 0.03) < 1e-8 and d["camera"]["fovy_degrees"] == 30, p' \
        "$TMP/sf.json" "$TMP/sf2.json" || fail "--scene-file: settings did not reach the bench"
else
    grep -q '"n": 1500,' "$TMP/sf.json" || fail "--scene-file: scene n is not 1500"
    grep -q '"sigma": 3,' "$TMP/sf2.json" || fail "--scene-file: --sigma 3 did not win"
fi
printf '{ "version": 1, "render": { "lighting": true } }\n' > "$TMP/lit.json"
"$BENCH" --scene-file "$TMP/lit.json" --n 1000 --frames 1 --no-progress > /dev/null 2> "$TMP/err"
rc=$?
[ "$rc" -eq 2 ] || fail "--scene-file with render.lighting exited $rc, not 2"
grep -q "'render.lighting' is not timed" "$TMP/err" || fail "render.lighting: message names no key"
"$BENCH" --scene-file "$TMP/missing.json" --no-progress > /dev/null 2> "$TMP/err"
rc=$?
[ "$rc" -eq 1 ] || fail "a missing --scene-file exited $rc, not 1"
echo "rbfbench CLI smoke test passed"
