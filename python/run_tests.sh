#!/usr/bin/env bash
# Builds and installs the Python package (pip install ./python: the C library is
# compiled into the extension), then runs its pytest suite in strict mode (a test
# that cannot run fails instead of skipping). Run by tools/scripts/run_tests.sh after the
# C suite, so build/tools/rbfrender exists for the bit-for-bit comparison.
# Extra arguments go to pytest.
set -uo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
bash python/setup_python.sh || exit 1
PY=$(bash python/python_env.sh) || exit 1
echo "python/run_tests.sh: pip install ./python ($PY)"
"$PY" -m pip install --no-build-isolation ./python || exit 1
export RBFVOL_TEST_STRICT=1
export RBFRENDER="${RBFRENDER:-$repo/build/tools/rbfrender}"
# Run from the tests folder so the installed package is imported, not ./python.
cd python/tests
"$PY" -m pytest -q -rs "$@"
rc=$?
if [ "$rc" -eq 5 ]; then
  echo "python/run_tests.sh: pytest collected no tests: that is a failure" >&2
  exit 1
fi
exit "$rc"
