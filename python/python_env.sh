#!/usr/bin/env bash
# Prints the Python interpreter rbfvol's Python package is installed into and
# tested with: $RBFVOL_PYTHON if set; else python3, unless that interpreter is
# "externally managed" (PEP 668, e.g. Debian's /usr/bin/python3, where pip may
# not install), in which case a virtual environment .venv/ in the repository is
# made (once) and its python is printed.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
if [ -n "${RBFVOL_PYTHON:-}" ]; then
  echo "$RBFVOL_PYTHON"; exit 0
fi
managed=$(python3 -c 'import sys, sysconfig, os
venv = sys.prefix != sys.base_prefix
print(int(not venv and os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED"))))')
if [ "$managed" = 0 ]; then
  command -v python3; exit 0
fi
if [ ! -x "$repo/.venv/bin/python3" ]; then
  python3 -m venv "$repo/.venv" >&2
fi
echo "$repo/.venv/bin/python3"
