#!/usr/bin/env bash
# Fresh machine to picture: installs what is missing (setup.sh), builds rbfvol
# (Release, CMake + Ninja, into build/) and renders the built-in demo scene to
# demo.png in the repository root, printing BVH build time, per-frame times and
# evaluations per second. Extra arguments go to rbfrender (e.g. --frames 5).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRBFVOL_BUILD_TOOLS=ON -DRBFVOL_BUILD_TESTS=ON
cmake --build build
build/tools/rbfrender --demo -o demo.png "$@"
