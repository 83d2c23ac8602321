#!/bin/sh
# usage: test_rbfrender_write_failure.sh RBFRENDER WORK_DIR
# rbfrender writing to a full disk (/dev/full through a symbolic link) must say
# so and exit non-zero, for every format, and never print "wrote".
set -u
R=$1 D=$2
rm -rf "$D"
mkdir -p "$D"
[ -w /dev/full ] || { echo "SKIPPED: no /dev/full"; exit 0; }
status=0
for ext in png exr pfm; do  # the formats rbfrender offers
  ln -s /dev/full "$D/out.$ext"
  "$R" --scene uniform --n 200 --width 32 --height 32 -o "$D/out.$ext" > "$D/out.txt" 2> "$D/err.txt"
  rc=$?
  if [ $rc -eq 0 ] || grep -q wrote "$D/out.txt" || ! grep -q "No space left" "$D/err.txt"; then
    echo "FAIL .$ext to /dev/full: exit $rc"; cat "$D/out.txt" "$D/err.txt"; status=1
  else
    echo "ok   .$ext to /dev/full: exit $rc, $(cat "$D/err.txt")"
  fi
  [ -L "$D/out.$ext" ] || { echo "FAIL .$ext: the link was replaced"; status=1; }
done
exit $status
