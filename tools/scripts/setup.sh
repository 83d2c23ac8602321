#!/usr/bin/env bash
# Idempotent Debian (bookworm) set-up for rbfvol: installs only the packages
# that are missing. Safe to run repeatedly; does nothing when all are present.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libopenimageio-dev libcmocka-dev libcjson-dev libhdf5-dev libnetcdf-dev
  zlib1g-dev libbz2-dev
  valgrind clang-14 libclang-rt-14-dev
  python3 python3-dev python3-venv python3-pip
  libsdl2-dev xvfb xauth
  python3-matplotlib
  ffmpeg # --mp4, and the MP4 cases of tests/tools/test_output_faults.sh
  libcairo2-dev fonts-dejavu-core
  openmpi-bin libopenmpi-dev # librbfvol_mpi and its mpirun tests (docs/distributed.md)
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  # dpkg -s also succeeds for removed-but-not-purged packages; check the status line.
  if ! dpkg -s "$pkg" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$pkg")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup.sh: all ${#PACKAGES[@]} packages present"
  bash "$(dirname "$0")/../../python/setup_python.sh"  # pip packages of python/ (idempotent)
  exit 0
fi

echo "setup.sh: installing: ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "setup.sh: not root and sudo is unavailable; install as root: ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update
"${SUDO[@]}" apt-get install -y "${missing[@]}"
echo "setup.sh: done"
bash "$(dirname "$0")/../../python/setup_python.sh"  # pip packages of python/ (idempotent)
