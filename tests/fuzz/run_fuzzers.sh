#!/usr/bin/env bash
# Builds the fuzz targets with clang-14 (libFuzzer + ASan + UBSan) straight from
# the sources (not through CMake) and runs each for SECONDS (default 20) on a
# copy of its seed corpus in tests/fuzz/corpus/<target>, FUZZ_JOBS (default: the
# number of CPUs) at a time. The reader sources are compiled once and linked into
# every target. Exits non-zero if any target crashes or breaks an invariant (the
# harnesses abort on a broken one).
#   bash tests/fuzz/run_fuzzers.sh [SECONDS] [TARGET...]
# Readers (xyz pdb mmcif lammps lammps_data gro dcd vasp trr xtc netcdf npy npy_side hdf5 trajectory paraview rbfp),
# topologies (psf prmtop)
# and the selection language (select) need only lib/io; scene_file (tools/common/scene_file_*.c)
# also link librbftools.a and librbfvol.a from a Release build (RBFVOL_BUILD,
# default build/: run tools/scripts/run_tests.sh first); without it they are skipped.
# Needs: clang-14, libclang-rt-14-dev, libhdf5-dev, libcjson-dev, zlib1g-dev,
# libbz2-dev, libembree-dev (libnetcdf-dev for the NetCDF reader).
set -euo pipefail
SECONDS_PER_TARGET=${1:-20}
[ $# -gt 0 ] && shift
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
OUT=${FUZZ_OUT:-/tmp/rbfvol_fuzz}
CC=${CC_FUZZ:-clang-14}
BUILD=${RBFVOL_BUILD:-$ROOT/build}
TARGETS=${*:-"xyz pdb mmcif lammps lammps_data gro dcd vasp trr xtc netcdf psf prmtop npy npy_side hdf5 trajectory paraview select rbfp scene_file"}
mkdir -p "$OUT"

# The readers without the files that need the core library (apply.c: the scene;
# field_sample.c: the sampler), plus the core's lib/runtime/error.c, which needs
# nothing else: a reader's failure is also the thread's last error (rbf_set_error)
# and every code is named there (rbf_status_name).
IO_SRCS="$ROOT/lib/runtime/error.c"
for f in "$ROOT"/lib/io/*.c; do
  case "$(basename "$f")" in apply.c|field_sample.c|field_sample_shared.c) ;; *) IO_SRCS="$IO_SRCS $f" ;; esac
done
HDF5_CFLAGS=$(pkg-config --cflags hdf5 2>/dev/null || echo "-I/usr/include/hdf5/serial")
HDF5_LIBS=$(pkg-config --libs hdf5 2>/dev/null || echo "-L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5")
CJSON_CFLAGS=$(pkg-config --cflags libcjson)
LIBS="$HDF5_LIBS $(pkg-config --libs libcjson) -lz -lbz2 -lm"
# AMBER NetCDF when libnetcdf is there, as in the CMake build (else its refusal is fuzzed)
if pkg-config --exists netcdf; then
  HDF5_CFLAGS="$HDF5_CFLAGS -DRBFVOL_HAVE_NETCDF=1 $(pkg-config --cflags netcdf)"
  LIBS="$(pkg-config --libs netcdf) $LIBS"
fi
SAN="address,undefined"
FLAGS="-std=c99 -g -O1 -Wall -Wextra -Werror -fno-sanitize-recover=undefined -I$ROOT/include -I$ROOT/lib/io -I$ROOT/lib/commit -I$ROOT/tools/common $HDF5_CFLAGS $CJSON_CFLAGS"

# libhdf5 (not ours) leaks on some corrupt files: suppressed by name only.
export LSAN_OPTIONS="suppressions=$HERE/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
JOBS=${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 1)}

# Each source once per run, instrumented (fuzzer-no-link: the coverage counters
# without libFuzzer's main), into $OUT/obj; a target is its harness plus these
# objects. Never kept from an earlier run: a changed header would not show.
rm -rf "$OUT/obj"
mkdir -p "$OUT/obj"
objects() {  # objects SRC... : compiles each source once, prints its object
  local src obj
  for src in "$@"; do
    obj="$OUT/obj/$(echo "${src#"$ROOT"/}" | tr / _).o"
    if [ ! -f "$obj" ]; then
      # shellcheck disable=SC2086
      $CC $FLAGS -fsanitize=fuzzer-no-link,$SAN -c -o "$obj" "$src"
    fi
    printf '%s ' "$obj"
  done
}
echo "== build the reader sources once"
IO_OBJS=$(objects $IO_SRCS)

build_target() {  # build_target T : links $OUT/fuzz_T; returns 2 when skipped
  local t=$1 objs=$IO_OBJS extra="" under_test
  case $t in
    scene_file)
      # The file under test is instrumented; the rest of the tools and the core
      # come uninstrumented from the Release build's static libraries.
      if [ ! -f "$BUILD/lib/librbfvol.a" ] || [ ! -f "$BUILD/tools/librbftools.a" ]; then
        echo "skip fuzz_$t: no $BUILD/lib/librbfvol.a or librbftools.a (build Release first)"
        return 2
      fi
      under_test=$(echo "$ROOT"/tools/common/scene_file_*.c)
      # the all-or-nothing writes of scene files (lib/commit, in rbfvol_image)
      # shellcheck disable=SC2086
      objs="$IO_OBJS $(objects "$ROOT/lib/io/apply.c" "$ROOT/lib/io/field_sample.c" "$ROOT/lib/commit/commit_file.c" $under_test)"
      extra="$BUILD/tools/librbftools.a $BUILD/lib/librbfvol.a -lembree3 -lpthread -lstdc++" ;;
  esac
  echo "== fuzz_$t: build"
  # shellcheck disable=SC2086
  $CC $FLAGS -fsanitize=fuzzer,$SAN -o "$OUT/fuzz_$t" "$HERE/fuzz_$t.c" $objs $extra $LIBS
}

run_target() {  # run_target T : one bounded run; its verdict line, its log on failure
  local t=$1 max_len=4096
  [ "$t" = hdf5 ] && max_len=16384
  rm -rf "$OUT/corpus_$t" "$OUT/artifacts_$t"
  mkdir -p "$OUT/corpus_$t" "$OUT/artifacts_$t"
  cp "$HERE/corpus/$t"/* "$OUT/corpus_$t/" 2>/dev/null || true
  if ! "$OUT/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -max_len=$max_len -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$OUT/artifacts_$t/" \
       "$OUT/corpus_$t" > "$OUT/fuzz_$t.log" 2>&1; then
    echo "FAIL fuzz_$t: crash, see $OUT/fuzz_$t.log and $OUT/artifacts_$t/"
    tail -40 "$OUT/fuzz_$t.log"
    return 1
  fi
  echo "ok   fuzz_$t: $(grep -E 'stat::number_of_executed_units' "$OUT/fuzz_$t.log" | awk '{print $2}') runs in ${SECONDS_PER_TARGET}s"
}

status=0
built=""
for t in $TARGETS; do
  rc=0
  build_target "$t" || rc=$?
  if [ $rc -eq 0 ]; then built="$built $t"; elif [ $rc -ne 2 ]; then status=1; fi
done

# JOBS runs at a time; each run's output is printed whole when it ends.
echo "== run each target ${SECONDS_PER_TARGET}s, $JOBS at a time"
pids=()
names=()
reap() {  # waits for the oldest run and prints its output
  local out="$OUT/run_${names[0]}.out"
  wait "${pids[0]}" || status=1
  cat "$out"
  rm -f "$out"
  pids=("${pids[@]:1}")
  names=("${names[@]:1}")
}
for t in $built; do
  [ ${#pids[@]} -ge "$JOBS" ] && reap
  run_target "$t" > "$OUT/run_$t.out" 2>&1 &
  pids+=($!)
  names+=("$t")
done
while [ ${#pids[@]} -gt 0 ]; do reap; done
exit $status
