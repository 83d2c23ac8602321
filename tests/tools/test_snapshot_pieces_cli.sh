#!/bin/sh
# rbfrender on a multi-file snapshot written with h5py (write_snapshot_pieces.py):
# any piece, or the stem, renders byte-identically to the same particles in one
# file; the series snap_004, snap_005 is a trajectory; a missing piece is named.
# Skipped (77) without h5py. usage: test_snapshot_pieces_cli.sh RBFRENDER PYTHON SCRIPT WORKDIR
set -u
R="$1"; PY="$2"; WRITE="$3"; D="$4"
. "$(dirname "$0")/cli_lib.sh"
"$PY" "$WRITE" "$D/snap" >/dev/null; rc=$?
[ "$rc" -eq 77 ] && { echo "h5py not installed: skipped"; exit 77; }
[ "$rc" -eq 0 ] || { echo "FAIL writing the snapshots"; exit 1; }
S="$D/snap"
TINY="--width 48 --height 48 --threads 2 --value-mode mass"

expect_rc 0 "one file" "$R" --file "$S/single_004.hdf5" $TINY -o "$D/one.png"
for f in snap_004.0.hdf5 snap_004.2.hdf5 snap_004; do
  expect_rc 0 "pieces from $f" "$R" --file "$S/$f" $TINY -o "$D/pieces.png"
  has "particles   12" "$f: the 12 particles of the 3 pieces"
  cmp -s "$D/one.png" "$D/pieces.png" && pass "$f: the image equals the one-file snapshot's" \
    || fail "$f: the image differs from the one-file snapshot's"
done
expect_rc 0 "a series of multi-file snapshots" "$R" --file "$S/snap_004.1.hdf5" --all-frames \
  $TINY -o "$D/f.png"
has "frames 0-1 of 2" "snap_004 and snap_005 are two frames"
rm "$S/snap_004.2.hdf5"
expect_rc 1 "a missing piece" "$R" --file "$S/snap_004.0.hdf5" $TINY -o "$D/x.png"
has "missing piece $S/snap_004.2.hdf5" "the message names the missing piece"

if [ "$fails" -eq 0 ]; then echo "snapshot pieces cli: all passed"; exit 0; fi
echo "snapshot pieces cli: $fails failed"
exit 1
