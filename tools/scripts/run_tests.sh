#!/usr/bin/env bash
# Fresh machine to test results: installs what is missing (setup.sh), builds
# rbfvol with its tests (Release, CMake + Ninja, into build/) and runs every
# test through CTest, then installs the Python package and runs its pytest
# suite. Extra arguments go to ctest (e.g. -R tools_); the tests run as many at
# a time as the machine has CPUs unless CTEST_PARALLEL_LEVEL says otherwise.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRBFVOL_BUILD_TOOLS=ON -DRBFVOL_BUILD_TESTS=ON
cmake --build build
export CTEST_PARALLEL_LEVEL=${CTEST_PARALLEL_LEVEL:-$(nproc)}
ctest --test-dir build --output-on-failure "$@"
bash python/run_tests.sh  # pip install ./python, then its pytest suite (docs/python.md)
