# Helpers for the tools' shell CLI tests (sourced; needs $D, the work dir).
# expect_rc CODE NAME CMD...: runs CMD (output in $D/out.txt), checks its exit code.
# has TEXT WHAT: $D/out.txt contains TEXT. Failures count in $fails.
rm -rf "$D" && mkdir -p "$D" || exit 1
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
expect_rc() { # expected-code name command...
  want="$1"; name="$2"; shift 2
  "$@" >"$D/out.txt" 2>&1
  got=$?
  if [ "$got" -eq "$want" ]; then pass "$name"; else fail "$name (exit $got, want $want)"; cat "$D/out.txt"; fi
}
has() { grep -q -- "$1" "$D/out.txt" || { fail "$2"; cat "$D/out.txt"; }; }
