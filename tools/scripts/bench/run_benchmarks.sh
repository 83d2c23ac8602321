#!/bin/sh
# Builds rbfbench (Release) and runs the benchmark presets of docs/rbfbench.md,
# writing docs/benchmarks/<name>.txt (the table) and <name>.json (everything).
#
#   tools/scripts/bench/run_benchmarks.sh [--build DIR] [--out DIR] [--frames N] [--quick]
#                                 [--no-sweeps]
#
# What runs (about 10-15 minutes on the 2-core reference machine):
#   peer, clustered1m            1024x1024, sse/avx2/avx512 (scalar is too slow at
#                                1 MP for the time budget: seconds to a minute per frame)
#   peer_256, clustered1m_256    the same scenes and cameras at 256x256 with every
#                                backend including scalar: the ratios to scalar
#   sweep_<knob>                 clustered1m at 512x512, widest backend: ms/frame
#                                and error for each value of dt, sigma, alpha-ext,
#                                exp, buffer-len, leaf-size (errors at 64x64: the
#                                direct reference is slow at sigma 5 or dt r/16)
# --quick runs everything on tiny scenes (a check that the script works).
# The machine is shared: every run alternates its variants frame by frame and
# reports medians; each .txt records the load average at start and end.
set -eu

ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD="$ROOT/build-bench"
OUT="$ROOT/docs/benchmarks"
FRAMES=5
QUICK=0
SWEEPS=1
while [ $# -gt 0 ]; do
    case "$1" in
    --build) BUILD=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --frames) FRAMES=$2; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --no-sweeps) SWEEPS=0; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown argument '$1'" >&2; exit 2 ;;
    esac
done

echo "== building rbfbench (Release) in $BUILD" >&2
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DRBFVOL_BUILD_TESTS=OFF > /dev/null
cmake --build "$BUILD" --target rbfbench -j "$(nproc)" > /dev/null
BENCH="$BUILD/tools/rbfbench"
mkdir -p "$OUT"

# What was built: the commit and whether the library sources were modified.
REV=$(git -C "$ROOT" rev-parse --short HEAD 2> /dev/null || echo unknown)
DIRTY=$(git -C "$ROOT" status --porcelain -- lib simd include 2> /dev/null | wc -l)
BUILT="built from $REV ($DIRTY modified/untracked files under lib/ simd/ include/)"

if [ "$QUICK" -eq 1 ]; then
    BIG="--n 20k --width 128 --height 128"
    SMALL="--n 20k --width 64 --height 64"
    SWEEP_SIZE="--n 20k --width 96 --height 96"
else
    BIG=""
    SMALL="--width 256 --height 256"
    SWEEP_SIZE="--width 512 --height 512"
fi

# run NAME ARGS...: rbfbench ARGS, table to NAME.txt, JSON to NAME.json.
run() {
    name=$1
    shift
    echo "== $name: rbfbench $*" >&2
    start=$(date +%s)
    {
        echo "# $BUILT; $(date -u '+%Y-%m-%d %H:%M UTC')"
        "$BENCH" "$@" --frames "$FRAMES" --json "$OUT/$name.json"
    } > "$OUT/$name.txt.tmp"
    mv "$OUT/$name.txt.tmp" "$OUT/$name.txt"
    echo "   $(($(date +%s) - start)) s" >&2
}

T0=$(date +%s)
# shellcheck disable=SC2086
run peer --preset peer $BIG --backends sse,avx2,avx512
# shellcheck disable=SC2086
run clustered1m --preset clustered1m $BIG --backends sse,avx2,avx512
# shellcheck disable=SC2086
run peer_256 --preset peer $SMALL --backends all
# shellcheck disable=SC2086
run clustered1m_256 --preset clustered1m $SMALL --backends all
if [ "$SWEEPS" -eq 1 ]; then
    for knob in buffer-len leaf-size exp dt sigma alpha-ext; do
        # shellcheck disable=SC2086
        run "sweep_$knob" --preset clustered1m $SWEEP_SIZE --sweep "$knob" --error-size 64
    done
fi
echo "== done in $(($(date +%s) - T0)) s; results in $OUT" >&2
