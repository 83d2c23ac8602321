#!/bin/sh
# usage: check_user_facing.sh [SOURCE_DIR]
# Fails if what users read (README files, docs/, the public headers, the
# tools' and examples' sources: their messages and comments) points at files
# that are not part of the repository (design or benchmark notes kept
# elsewhere) or at issue numbers of the project's tracker: users have neither.
# Conventions belong in docs/conventions.md, in the repository's own words.
set -eu
ROOT=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$ROOT"

PATTERN='shared/[A-Za-z_]+\.md|\b(DESIGN|BENCHMARKS|STYLE|PROTOCOL|OWNERS)\.md\b|/work/|\b[Ii]ssues? ?#?[0-9]+\b|\b[Ii]ssue-[0-9]+\b'

files=$(find . -path ./build -prune -o -path './build-*' -prune -o -path ./.git -prune -o -type f \
          \( -name 'README*.md' -o -path './docs/*.md' -o -path './include/*.h' \
             -o -path './tools/*' -o -path './examples/*' \) -print | sort)
# shellcheck disable=SC2086
hits=$(grep -nHE "$PATTERN" $files 2>/dev/null || true)
if [ -n "$hits" ]; then
  echo "FAIL: user-facing files refer to notes outside the repository or to issue numbers:"
  echo "$hits" | sed 's/^/  /'
  echo "Say it in the repository's words instead (conventions: docs/conventions.md)."
  exit 1
fi
echo "ok: $(echo "$files" | wc -l) user-facing files, no outside references"
