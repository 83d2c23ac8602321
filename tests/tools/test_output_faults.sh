#!/bin/sh
# Fault injection for every file rbfrender writes: PNG, EXR and PFM images,
# scene files (--save-scene), raw particles (--write-raw) and MP4 (--mp4, when
# ffmpeg is installed). They all go through one commit (lib/commit), and each
# must be all or nothing. Five faults per output:
#  - a full file system: a file-size limit (ulimit -f, with SIGXFSZ ignored,
#    so the write fails with EFBIG the way ENOSPC would);
#  - /dev/full, reached through a symbolic link (written in place);
#  - a directory that does not exist;
#  - a read-only directory (a read-only bind mount as root, who ignores
#    permission bits; chmod otherwise);
#  - kill -9 once the new file is written, just before it replaces the old one
#    (the test-only hook RBFVOL_TEST_COMMIT_PAUSE, lib/commit/commit_file.h).
# Each case checks: non-zero exit with a message naming the file, the old
# file byte for byte as it was, and nothing else left in its directory. For
# --mp4, a missing or read-only directory must fail before any frame renders.
# usage: test_output_faults.sh PATH/TO/rbfrender WORKDIR
set -u
R="$1"
D="$2"
[ -d "$D/ro" ] && umount "$D/ro" 2>/dev/null
. "$(dirname "$0")/cli_lib.sh"
trap 'umount "$D/ro" 2>/dev/null' EXIT

KINDS="png exr pfm scene raw"
if command -v ffmpeg >/dev/null 2>&1; then KINDS="$KINDS mp4"; else echo "skipped mp4: ffmpeg is not installed"; fi

# A 40-frame trajectory for --mp4, small frames with detail that does not
# compress away (the MP4 must outgrow every frame's PNG, see the size limit).
awk 'BEGIN { s = 12345; for (f = 0; f < 40; ++f) { print 30; print "frame " f;
  for (i = 0; i < 30; ++i) { s = (s * 1103515245 + 12345) % 2147483648; x = s / 2147483648;
    s = (s * 1103515245 + 12345) % 2147483648; y = s / 2147483648;
    s = (s * 1103515245 + 12345) % 2147483648; z = s / 2147483648;
    printf "C %.4f %.4f %.4f\n", 4 * x + 0.05 * f, 4 * y, 4 * z } } }' >"$D/traj.xyz"
FR="$D/frames"
mkdir -p "$FR"

# args KIND PATH VARIANT: the arguments that write output KIND to PATH; two
# variants give two different contents (the old file and the new one).
args() {
  case $1 in
  png | exr | pfm) echo "--scene uniform --n 300 --seed $3 --width 32 --height 32 --threads 1 --quiet -o $2" ;;
  scene) echo "--scene uniform --n 300 --seed $3 --width 8 --height 8 --threads 1 --quiet --save-scene $2" ;;
  raw) echo "--scene uniform --n 300 --seed $3 --threads 1 --quiet --write-raw $2" ;;
  mp4) echo "--file $D/traj.xyz --all-frames --width 24 --height 24 --threads 1 --quiet --fps $((9 + $3)) -o $FR/f.png --mp4 $2" ;;
  esac
}
ext() { case $1 in scene) echo json ;; raw) echo rbfp ;; *) echo "$1" ;; esac; }

# old KIND DIR: writes p=DIR/old.EXT (variant 1) and its copy $D/ref.
old() {
  p="$2/old.$(ext "$1")"
  # shellcheck disable=SC2046
  "$R" $(args "$1" "$p" 1) >"$D/setup.txt" 2>&1 || { cat "$D/setup.txt"; fail "$1: set-up write"; }
  cp "$p" "$D/ref"
}

# verdict NAME RC PATH DIR LISTING: the checks every fault shares.
verdict() {
  name=$1 rc=$2 p=$3 dir=$4 before=$5
  ok=1
  [ "$rc" -ne 0 ] || { fail "$name: exit 0"; ok=0; }
  grep -q "rbfrender: .*$(basename "$p")" "$D/err.txt" || { fail "$name: no message naming the file"; ok=0; }
  cmp -s "$p" "$D/ref" || { fail "$name: the old file changed ($(wc -c <"$p") bytes, was $(wc -c <"$D/ref"))"; ok=0; }
  [ "$(ls -A "$dir")" = "$before" ] || { fail "$name: left in the directory: $(ls -A "$dir" | tr '\n' ' ')"; ok=0; }
  if [ $ok -eq 1 ]; then pass "$name: exit $rc, $(grep rbfrender: "$D/err.txt" | head -1)"; else cat "$D/err.txt"; fi
}

# 1. A full file system: a size limit below the new file (but above every
# frame of an MP4, so that the MP4 is what fails).
full_fs() {
  k=$1 dir="$D/fs_$1"
  mkdir -p "$dir"
  old "$k" "$dir"
  blocks=1 # of 512 bytes
  if [ "$k" = mp4 ]; then
    big=$(ls -l "$FR" | awk 'NR > 1 && $5 > m { m = $5 } END { print m + 0 }')
    blocks=$((big / 512 + 1))
  fi
  if [ "$(wc -c <"$p")" -le $((blocks * 512)) ]; then
    fail "$k: set-up: the output ($(wc -c <"$p") bytes) fits under the size limit"
    return
  fi
  before=$(ls -A "$dir")
  # shellcheck disable=SC2046
  (trap '' XFSZ; ulimit -f $blocks; exec "$R" $(args "$k" "$p" 2)) >"$D/err.txt" 2>&1
  verdict "$k on a full file system (ulimit -f $blocks)" $? "$p" "$dir" "$before"
  [ "$k" != mp4 ] || grep -q -- "--mp4" "$D/err.txt" || fail "mp4 full fs: the failure is not the MP4's"
}

# 2. /dev/full through a symbolic link: written in place, reported, the link kept.
dev_full() {
  k=$1 dir="$D/devfull_$1"
  [ -w /dev/full ] || { echo "skipped $k to /dev/full: no /dev/full"; return; }
  mkdir -p "$dir"
  p="$dir/full.$(ext "$k")"
  ln -s /dev/full "$p"
  # shellcheck disable=SC2046
  "$R" $(args "$k" "$p" 2) >"$D/err.txt" 2>&1
  rc=$?
  if [ $rc -ne 0 ] && [ -L "$p" ] && [ "$(ls -A "$dir")" = "$(basename "$p")" ] &&
    grep -q "rbfrender: .*full.$(ext "$k")" "$D/err.txt"; then
    pass "$k to /dev/full: exit $rc, $(grep rbfrender: "$D/err.txt" | head -1)"
  else
    fail "$k to /dev/full: exit $rc, link kept: $([ -L "$p" ] && echo yes || echo no)"
    cat "$D/err.txt"
  fi
}

# 3. A directory that does not exist: refused before the work (for --mp4,
# before any frame is rendered), nothing created.
missing_dir() {
  k=$1
  rm -f "$FR"/*
  p="$D/no_such_dir/out.$(ext "$k")"
  # shellcheck disable=SC2046
  "$R" $(args "$k" "$p" 2) >"$D/err.txt" 2>&1
  rc=$?
  if [ $rc -ne 0 ] && [ ! -e "$D/no_such_dir" ] && grep -q "does not exist" "$D/err.txt" &&
    [ -z "$(ls -A "$FR")" ]; then
    pass "$k into a missing directory: exit $rc, $(grep rbfrender: "$D/err.txt" | head -1)"
  else
    fail "$k into a missing directory: exit $rc, frames rendered: $(ls "$FR" | wc -l)"
    cat "$D/err.txt"
  fi
}

# 4. A read-only directory holding the old file.
read_only() {
  k=$1 dir="$D/ro"
  mkdir -p "$dir"
  rm -f "$dir"/* "$FR"/*
  old "$k" "$dir"
  rm -f "$FR"/*
  if [ "$(id -u)" -eq 0 ]; then
    if ! { mount --bind "$dir" "$dir" && mount -o remount,ro,bind "$dir"; } 2>/dev/null; then
      umount "$dir" 2>/dev/null
      echo "skipped $k in a read-only directory: root, and no bind mount here"
      return
    fi
  else
    chmod 555 "$dir"
  fi
  before=$(ls -A "$dir")
  # shellcheck disable=SC2046
  "$R" $(args "$k" "$p" 2) >"$D/err.txt" 2>&1
  rc=$?
  if [ "$(id -u)" -eq 0 ]; then umount "$dir"; else chmod 755 "$dir"; fi
  verdict "$k in a read-only directory" $rc "$p" "$dir" "$before"
  [ "$k" != mp4 ] || [ -z "$(ls -A "$FR")" ] || fail "mp4 read-only: frames were rendered before the refusal"
}

# 5. kill -9 with the new file complete but not yet in place.
killed() {
  k=$1 dir="$D/kill_$1"
  mkdir -p "$dir"
  old "$k" "$dir"
  before=$(ls -A "$dir")
  rm -f "$D/paused"
  # shellcheck disable=SC2046
  RBFVOL_TEST_COMMIT_PAUSE="$D/paused" RBFVOL_TEST_COMMIT_PAUSE_FOR="$p" \
    "$R" $(args "$k" "$p" 2) >"$D/err.txt" 2>&1 &
  pid=$!
  i=0
  while [ ! -e "$D/paused" ] && kill -0 $pid 2>/dev/null && [ $i -lt 600 ]; do
    sleep 0.1
    i=$((i + 1))
  done
  [ -e "$D/paused" ] || fail "$k kill -9: the commit never paused"
  kill -9 $pid 2>/dev/null
  wait $pid
  rc=$?
  echo "rbfrender: killed while committing $(basename "$p")" >>"$D/err.txt"
  verdict "$k killed (-9) before its rename" $rc "$p" "$dir" "$before"
  [ $rc -eq 137 ] || fail "$k kill -9: exit $rc, not 137 (killed)"
}

for k in $KINDS; do
  full_fs "$k"
  dev_full "$k"
  missing_dir "$k"
  read_only "$k"
  killed "$k"
done

# --mp4 "" is refused up front, not taken for "no MP4".
if command -v ffmpeg >/dev/null 2>&1; then
  rm -f "$FR"/*
  expect_rc 2 "--mp4 ''" "$R" --file "$D/traj.xyz" --all-frames --width 24 --height 24 -o "$FR/f.png" --mp4 ""
  has "--mp4 needs a file name" "--mp4 '' message"
  [ -z "$(ls -A "$FR")" ] && pass "--mp4 '': no frame rendered" || fail "--mp4 '': frames rendered"
  # A name without .mp4 is still an MP4 (ffmpeg is told the format).
  expect_rc 0 "--mp4 without an extension" "$R" $(args mp4 "$D/movie" 1)
  head -c 8 "$D/movie" | tail -c 4 | grep -q ftyp && pass "movie is an MP4" || fail "movie is an MP4"
fi

# A FIFO destination is written in place: its reader gets exactly the bytes a
# regular file gets (the write waits for a reader, as any writer of a FIFO does;
# the format comes from the FIFO's name).
for k in png pfm; do
  rm -f "$D/pipe.$k"
  if ! mkfifo "$D/pipe.$k" 2>/dev/null; then echo "skipped FIFO output: mkfifo failed here"; break; fi
  cat "$D/pipe.$k" >"$D/from_pipe.$k" &
  reader=$!
  # shellcheck disable=SC2046
  timeout 60 "$R" $(args "$k" "$D/pipe.$k" 1) >"$D/err.txt" 2>&1
  rc=$?
  [ $rc -eq 0 ] || kill $reader 2>/dev/null
  wait $reader
  # shellcheck disable=SC2046
  "$R" $(args "$k" "$D/plain.$k" 1) >/dev/null 2>&1
  [ $rc -eq 0 ] && [ -p "$D/pipe.$k" ] && cmp -s "$D/from_pipe.$k" "$D/plain.$k" &&
    pass "$k through a FIFO: the bytes of a regular file, the FIFO kept" ||
    { cat "$D/err.txt"; fail "$k through a FIFO (exit $rc)"; }
  rm -f "$D/pipe.$k"
done

[ "$fails" -eq 0 ] && echo "all passed" || echo "$fails failed"
[ "$fails" -eq 0 ]
