#!/bin/sh
# usage: test_rbfrender_mpi.sh NP RBFRENDER RBFRENDER_MPI DATA_DIR MPIEXEC [MPI FLAGS...]
# rbfrender-mpi at NP ranks against rbfrender with the same options, on a raw
# .rbfp file (written by rbfrender from a generated scene), a PDB file, an
# HDF5 snapshot and a .npy file:
# rank 0's PFM image equals rbfrender's to 1e-5 per float (alpha-ext 1, so no
# early termination differs between bricks). With --verbose every rank says
# what it read: for .rbfp, HDF5 and .npy each rank exactly its slice
# [N r / NP, N (r + 1) / NP), the counts adding to N (N as rbfrender reports
# it); for PDB (read whole) rank 0 all N and the others received theirs. Then the failures: a refused
# option and a missing file make every rank exit non-zero, with the message.
set -u
np=$1 render=$2 render_mpi=$3 data=$4
shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
fail() { echo "FAIL: $*"; exit 1; }

# compare A.pfm B.pfm: max abs difference of the floats, <= 1e-5
compare() {
  python3 - "$1" "$2" <<'PY'
import struct, sys
def read(path):
    with open(path, 'rb') as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        n = w * h * (3 if kind == b'PF' else 1)
        data = f.read()
    assert len(data) == 4 * n, path
    return (w, h), struct.unpack(('<' if scale < 0 else '>') + 'f' * n, data)
sa, a = read(sys.argv[1])
sb, b = read(sys.argv[2])
if sa != sb:
    sys.exit('sizes differ: %s %s' % (sa, sb))
diff = max(abs(x - y) for x, y in zip(a, b))
peak = max(abs(x) for x in a)
print('max abs difference %.3g (image peak %.3g)' % (diff, peak))
sys.exit(0 if diff <= 1e-5 and peak > 0.05 else 1)
PY
}

"$render" --quiet --scene clustered --n 20000 --seed 7 --write-raw "$tmp/cloud.rbfp" ||
  fail "rbfrender could not write the raw file"

# slices READS N LOG: LOG's "rank R: read particles [a, b) of N" lines; READS
# "slice": one per rank, a = N R / np, b = N (R + 1) / np, counts adding to N;
# "whole": rank 0 read [0, N), every other rank received its part, none read
check_slices() {
  awk -v np="$np" -v n="$2" -v how="$1" '
    /^rank [0-9]+: read particles \[/ {
      r = $2 + 0; split($0, f, /[][,)]/); a = f[2] + 0; b = f[3] + 0; of = $NF + 0
      if (r in seen) { print "rank " r " read twice"; bad = 1 }
      seen[r] = 1; lines++; total += b - a
      if (of != n) { print "rank " r " says N = " of ", rbfrender " n; bad = 1 }
      if (how == "slice" && (a != int(n * r / np) || b != int(n * (r + 1) / np))) {
        print "rank " r " read [" a ", " b "), its slice is [" int(n * r / np) ", " \
              int(n * (r + 1) / np) ")"; bad = 1 }
      if (how == "whole" && (r != 0 || a != 0 || b != n)) {
        print "rank " r " read [" a ", " b ") of a file read whole by rank 0"; bad = 1 }
    }
    /^rank [0-9]+: received particles/ { received++ }
    END {
      want = how == "slice" ? np : 1
      if (lines != want) { print lines " ranks read, expected " want; bad = 1 }
      if (total != n) { print "the ranks read " total " particles of " n; bad = 1 }
      if (how == "whole" && received != np - 1) { print received " ranks received"; bad = 1 }
      exit bad
    }' "$3"
}

# case NAME READS OPTIONS...: both programs, the same options; READS as check_slices
case_() {
  name=$1 reads=$2
  shift 2
  "$render" "$@" -o "$tmp/$name.ref.pfm" > "$tmp/$name.ref.log" || fail "$name: rbfrender failed"
  n=$(awk '$1 == "particles" { print $2 + 0; exit }' "$tmp/$name.ref.log")
  "$MPIEXEC" -np "$np" $MPIFLAGS "$render_mpi" --quiet --verbose "$@" -o "$tmp/$name.mpi.pfm" \
    2> "$tmp/$name.mpi.err" || fail "$name: rbfrender-mpi at $np ranks failed"
  compare "$tmp/$name.ref.pfm" "$tmp/$name.mpi.pfm" || fail "$name: the images differ"
  check_slices "$reads" "$n" "$tmp/$name.mpi.err" ||
    fail "$name: the ranks did not read what they should: $(cat "$tmp/$name.mpi.err")"
  echo "ok $name at $np ranks, N = $n, read: $reads"
}
MPIEXEC=$1
shift
MPIFLAGS="$*"

case_ raw slice --file "$tmp/cloud.rbfp" --width 96 --height 80 --alpha-ext 1 --threads 1
case_ raw_ortho slice --file "$tmp/cloud.rbfp" --width 64 --height 64 --alpha-ext 1 --view z \
  --colormap viridis --threads 1
case_ pdb whole --file "$data/charmm_adk.pdb" --no-spheres --no-light --width 80 --height 72 \
  --alpha-ext 1 --threads 1
# an HDF5 snapshot with a Density: both programs colour by it
case_ hdf5 slice --file "$data/snap_gadget.hdf5" --width 48 --height 40 --alpha-ext 1 --threads 1
# signed values whose negatives are all in the last slice (the file's last 5 of
# 3000 particles, a small blob of its own whose Phi < 0 is too weak to count as
# signed by itself): the both-signs test (a symmetric range, the diverging
# map) needs every rank's values, not rank 0's slice
python3 - "$tmp/signed.rbfp" <<'PY' || fail "cannot write the signed .rbfp"
import random, struct, sys
n = 3000
rnd = random.Random(5)
xyz = [rnd.uniform(-1.0, 0.6) for _ in range(3 * (n - 5))]
for k in range(5):
    xyz += [0.9 + 0.02 * k, 0.9, 0.9]
values = [rnd.uniform(0.2, 1.0) for _ in range(n - 5)] + [-0.01] * 5
with open(sys.argv[1], 'wb') as f:
    f.write(b'RBFP' + struct.pack('<IQII', 1, n, 2, 1) + struct.pack('<ff', 0.12, 1.0))
    f.write(struct.pack('<%df' % (3 * n), *xyz) + struct.pack('<%df' % n, *values))
PY
case_ signed slice --file "$tmp/signed.rbfp" --width 48 --height 40 --alpha-ext 1 --threads 1
# a .npy file of positions with its values beside it: both read by offsets
case_ npy slice --file "$data/points16.npy" --npy-values "$data/values16.npy" --width 48 \
  --height 40 --alpha-ext 1 --threads 1

# every_rank_fails CODE PATTERN OPTIONS...: each rank's exit status recorded
every_rank_fails() {
  code=$1 pattern=$2
  shift 2
  : > "$tmp/status"
  # the wrapper exits 0, so that mpirun does not kill the other ranks at the
  # first non-zero exit before they record theirs; a rank left waiting is
  # caught by the timeout (its status is then missing)
  timeout 60 "$MPIEXEC" -np "$np" $MPIFLAGS sh -c '"$@"; echo "$?" >> "'"$tmp/status"'"' sh \
    "$render_mpi" "$@" > "$tmp/log" 2>&1
  cat "$tmp/log"
  [ "$(grep -c "^$code\$" "$tmp/status")" -eq "$np" ] ||
    fail "expected exit $code on all $np ranks, got: $(tr '\n' ' ' < "$tmp/status")"
  grep -q -- "$pattern" "$tmp/log" || fail "no message naming '$pattern'"
  echo "ok every rank exits $code ($pattern)"
}
every_rank_fails 2 "--target-error" --file "$tmp/cloud.rbfp" --target-error 0.01 -o "$tmp/x.png"
every_rank_fails 2 "--all-frames" --file "$tmp/cloud.rbfp" --all-frames -o "$tmp/x.png"
every_rank_fails 2 "--fields" --file "$tmp/cloud.rbfp" --fields 0 -o "$tmp/x.png"
every_rank_fails 1 "missing.rbfp" --file "$tmp/missing.rbfp" -o "$tmp/x.png"
[ ! -e "$tmp/x.png" ] || fail "a failed run wrote an image"
echo "PASS"
