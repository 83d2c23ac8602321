#!/bin/sh
# tools/scripts/plot_tradeoff.py on hand-made rbfbench JSON whose Pareto front is
# known: the front it prints must be exactly that, and with matplotlib it
# must write a PNG. Usage: test_plot_tradeoff.sh PATH/TO/plot_tradeoff.py
# (exit 77 = skipped when python3 is missing).
set -u
PLOT=${1:?usage: test_plot_tradeoff.sh PATH/TO/plot_tradeoff.py}
command -v python3 > /dev/null || { echo "SKIPPED: no python3"; exit 77; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# dt sweep: (10 ms, 1e-2) (20, 4e-3) (40, 5e-3: dominated by 20 ms) ;
# grid: (15, 2e-2: dominated by 10 ms) (30, 1e-3) ; a point without error.
cat > "$TMP/a.json" <<'JSON'
{"tool": "rbfbench", "threads": 2, "sweep": "dt",
 "scene": {"name": "test", "n": 10},
 "params": {"width": 64, "height": 64, "sigma": 2, "kernel": "gaussian"},
 "results": [
  {"backend": "avx512", "value": 0.4, "median_ms": 10, "kernel": "gaussian",
   "error": {"rmse": 1e-5, "max_abs": 1e-4}, "error_converged": {"rmse": 1e-2, "max_abs": 5e-2}},
  {"backend": "avx512", "value": 0.2, "median_ms": 20, "kernel": "gaussian",
   "error": {"rmse": 1e-5, "max_abs": 1e-4}, "error_converged": {"rmse": 4e-3, "max_abs": 1e-2}},
  {"backend": "avx512", "value": 0.1, "median_ms": 40, "kernel": "gaussian",
   "error": {"rmse": 1e-5, "max_abs": 1e-4}, "error_converged": {"rmse": 5e-3, "max_abs": 2e-3}},
  {"backend": "avx512", "value": 0.05, "median_ms": 80, "kernel": "gaussian", "error": null}
 ],
 "grid_baseline": [
  {"spacing": 0.5, "median_ms": 15, "error": {"rmse": 2e-2, "max_abs": 1e-1}},
  {"spacing": 0.25, "median_ms": 30, "error": {"rmse": 1e-3, "max_abs": 3e-2}}
 ]}
JSON
python3 "$PLOT" "$TMP/a.json" --print-front > "$TMP/front" || fail "exit status"
cut -f1,2,4 "$TMP/front" > "$TMP/got"
printf '10\t0.01\t0.4\n20\t0.004\t0.2\n30\t0.001\th=0.25\n' > "$TMP/want"
cmp -s "$TMP/got" "$TMP/want" || { cat "$TMP/got"; fail "rmse front"; }
# by max abs the 40 ms point (2e-3) beats the grid's 3e-2 and is on the front
python3 "$PLOT" "$TMP/a.json" --metric max_abs --print-front | cut -f1 | tr '\n' ' ' \
    > "$TMP/got2"
[ "$(cat "$TMP/got2")" = "10 20 40 " ] || fail "max_abs front: $(cat "$TMP/got2")"
python3 "$PLOT" "$TMP/missing.json" > /dev/null 2>&1 && fail "missing file accepted"
if python3 -c 'import matplotlib' 2> /dev/null; then
    python3 "$PLOT" "$TMP/a.json" -o "$TMP/p.png" > /dev/null || fail "plot exit status"
    head -c 8 "$TMP/p.png" | od -An -tx1 | grep -q '89 50 4e 47' || fail "not a PNG"
else
    echo "matplotlib missing: the plot itself not checked"
fi
echo "plot_tradeoff test passed"
