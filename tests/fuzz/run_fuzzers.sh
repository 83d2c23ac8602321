#!/bin/sh
# Builds the rbfvol_io fuzz targets with clang-14 (libFuzzer + ASan + UBSan),
# straight from the sources (not through CMake), and runs each for SECONDS
# (default 20) on a copy of its seed corpus. Exits non-zero if any target crashes.
# Needs: clang-14, libclang-rt-14-dev, libhdf5-dev, libcjson-dev, zlib1g-dev, libbz2-dev.
set -eu
SECONDS_PER_TARGET=${1:-20}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
OUT=${FUZZ_OUT:-/tmp/rbfvol_fuzz}
CC=${CC_FUZZ:-clang-14}
mkdir -p "$OUT"

# The readers without the two files that need the core library (apply.c,
# status_name.c); fuzzing needs neither.
SRCS=""
for f in "$ROOT"/lib/io/*.c; do
  case "$(basename "$f")" in apply.c|status_name.c) ;; *) SRCS="$SRCS $f" ;; esac
done
HDF5_CFLAGS=$(pkg-config --cflags hdf5 2>/dev/null || echo "-I/usr/include/hdf5/serial")
HDF5_LIBS=$(pkg-config --libs hdf5 2>/dev/null || echo "-L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5")
FLAGS="-std=c99 -g -O1 -Wall -Wextra -Werror -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -I$ROOT/include -I$ROOT/lib/io $HDF5_CFLAGS"

status=0
for t in xyz pdb lammps npy paraview; do
  echo "== fuzz_$t: build"
  # shellcheck disable=SC2086
  $CC $FLAGS -o "$OUT/fuzz_$t" "$HERE/fuzz_$t.c" $SRCS $HDF5_LIBS $(pkg-config --libs libcjson) -lz -lbz2 -lm
  rm -rf "$OUT/corpus_$t" "$OUT/artifacts_$t"
  mkdir -p "$OUT/corpus_$t" "$OUT/artifacts_$t"
  cp "$HERE/corpus/$t"/* "$OUT/corpus_$t/" 2>/dev/null || true
  echo "== fuzz_$t: run ${SECONDS_PER_TARGET}s"
  if ! "$OUT/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -max_len=4096 -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$OUT/artifacts_$t/" \
       "$OUT/corpus_$t" > "$OUT/fuzz_$t.log" 2>&1; then
    echo "FAIL fuzz_$t: crash, see $OUT/fuzz_$t.log and $OUT/artifacts_$t/"
    tail -40 "$OUT/fuzz_$t.log"
    status=1
  else
    echo "ok   fuzz_$t: $(grep -E 'stat::number_of_executed_units' "$OUT/fuzz_$t.log" | awk '{print $2}') runs"
  fi
done
exit $status
