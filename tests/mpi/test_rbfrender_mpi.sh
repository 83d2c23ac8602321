#!/bin/sh
# usage: test_rbfrender_mpi.sh NP RBFRENDER RBFRENDER_MPI DATA_DIR MPIEXEC [MPI FLAGS...]
# rbfrender-mpi at NP ranks against rbfrender with the same options, on a raw
# .rbfp file (written by rbfrender from a generated scene), a PDB file and an
# HDF5 snapshot:
# rank 0's PFM image equals rbfrender's to 1e-5 per float (alpha-ext 1, so no
# early termination differs between bricks). Then the failures: a refused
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

# case NAME OPTIONS...: both programs, the same options
case_() {
  name=$1
  shift
  "$render" --quiet "$@" -o "$tmp/$name.ref.pfm" || fail "$name: rbfrender failed"
  "$MPIEXEC" -np "$np" $MPIFLAGS "$render_mpi" --quiet "$@" -o "$tmp/$name.mpi.pfm" ||
    fail "$name: rbfrender-mpi at $np ranks failed"
  compare "$tmp/$name.ref.pfm" "$tmp/$name.mpi.pfm" || fail "$name: the images differ"
  echo "ok $name at $np ranks"
}
MPIEXEC=$1
shift
MPIFLAGS="$*"

case_ raw --file "$tmp/cloud.rbfp" --width 96 --height 80 --alpha-ext 1 --threads 1
case_ raw_ortho --file "$tmp/cloud.rbfp" --width 64 --height 64 --alpha-ext 1 --view z \
  --colormap viridis --threads 1
case_ pdb --file "$data/charmm_adk.pdb" --no-spheres --no-light --width 80 --height 72 \
  --alpha-ext 1 --threads 1
# an HDF5 snapshot with a Density: both programs colour by it
case_ hdf5 --file "$data/snap_gadget.hdf5" --width 48 --height 40 --alpha-ext 1 --threads 1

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
