#!/usr/bin/env bash
# The Python extension built with a sanitizer (thread or address) and the
# threaded tests run against it: renders, projections, updates and deletes in
# threads (tests/test_concurrency.py), with the sanitizer halting on its first
# report. The interpreter is not instrumented, so the runtime is preloaded;
# Embree is not either (tests/tsan.supp says why its allocator calls are not
# recorded). usage: python/run_sanitized.sh thread|address [pytest args]
set -euo pipefail
kind=${1:?usage: run_sanitized.sh thread|address [pytest args]}
shift
case $kind in thread | address) ;; *) echo "run_sanitized.sh: thread or address, not '$kind'" >&2; exit 2 ;; esac
repo="$(cd "$(dirname "$0")/.." && pwd)"
py="$(bash "$repo/python/python_env.sh")"
# the interpreter itself, not a launcher script (a preloaded sanitizer must start with it)
py="$("$py" -c 'import sys; print(sys.executable)')"
build="$repo/build-py-$kind"
flags="-fsanitize=$kind"
[ "$kind" = address ] && flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O0 (Debug): a sanitizer at -O2 spends minutes of CPU on each SIMD kernel (ASan ~10),
# at -O0 seconds, and the tests' images are tiny
cmake -S "$repo/python" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DPython_EXECUTABLE="$py" -Dnanobind_DIR="$("$py" -m nanobind --cmake_dir)" \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$build" --target _core
pkg="$build/pkg"
rm -rf "$pkg" && mkdir -p "$pkg"
cp -r "$repo/python/rbfvol" "$pkg/"
cp "$build"/_core*.so "$pkg/rbfvol/"
if [ "$kind" = thread ]; then
  runtime="$(gcc -print-file-name=libtsan.so)"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$repo/tests/tsan.supp"
else
  runtime="$(gcc -print-file-name=libasan.so)"
  # the interpreter's own allocations are never freed at exit: leaks are not ours to judge here
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi
runtime="$(readlink -f "$runtime")"
# ASan intercepts C++ throws only if libstdc++ is loaded with it (the interpreter is C)
[ "$kind" = address ] && runtime="$runtime $(readlink -f "$(gcc -print-file-name=libstdc++.so)")"
cd "$repo/python/tests"
# the child interpreters of test_concurrency.py inherit the preload and the path
PYTHONPATH="$pkg" LD_PRELOAD="$runtime" "$py" -c 'import rbfvol, sys; sys.exit(0 if rbfvol.__file__.startswith(sys.argv[1]) else 1)' "$pkg" ||
  { echo "run_sanitized.sh: the sanitized package did not load" >&2; exit 1; }
PYTHONPATH="$pkg" LD_PRELOAD="$runtime" "$py" -m pytest -q -p no:cacheprovider "${@:-test_concurrency.py}"
