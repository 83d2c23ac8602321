#!/usr/bin/env bash
# Installs the pip packages the Python package, its tests and examples need,
# only those missing (idempotent), into the interpreter python_env.sh picks.
# Called by tools/scripts/setup.sh. Nothing is pinned. mpi4py compiles against the
# MPI that setup.sh installs (Open MPI), so it comes after that.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
PY=$(bash "$here/python_env.sh")
# pip name : import name
NEEDED="scikit-build-core:scikit_build_core nanobind:nanobind numpy:numpy pytest:pytest
matplotlib:matplotlib MDAnalysis:MDAnalysis MDAnalysisTests:MDAnalysisTests ase:ase h5py:h5py
mpi4py:mpi4py"
missing=()
for pair in $NEEDED; do
  if ! "$PY" -c "import ${pair#*:}" 2>/dev/null; then
    missing+=("${pair%%:*}")
  fi
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup_python.sh: all pip packages present ($PY)"
  exit 0
fi
echo "setup_python.sh: installing into $PY: ${missing[*]}"
"$PY" -m pip install "${missing[@]}"
