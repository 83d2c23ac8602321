#!/bin/sh
# Peak memory of loading a 10M-particle XYZ file with rbfload.
# usage: tools/scripts/bench_load.sh [RBFLOAD] [N]   (RBFLOAD default: build/tools/rbfload)
# Prints rbfload's report, the peak RSS from /usr/bin/time -v, and the ratio of
# peak RSS to the loaded arrays' size (the target is <= 1.5).
set -eu
RBFLOAD=${1:-build/tools/rbfload}
N=${2:-10000000}
FILE=/tmp/rbfvol_bench_${N}.xyz
[ -x "$RBFLOAD" ] || { echo "bench_load: no rbfload at $RBFLOAD (build it first)"; exit 2; }
[ -x /usr/bin/time ] || { echo "bench_load: /usr/bin/time missing (apt-get install time)"; exit 2; }
if [ ! -s "$FILE" ]; then
  echo "generating $FILE ($N atoms)"
  awk -v n="$N" 'BEGIN { srand(1); print n; print "bench silica";
    for (i = 0; i < n; i++)
      printf "%s %.5f %.5f %.5f\n", (i % 3 ? "O" : "Si"), rand() * 100, rand() * 100, rand() * 100 }' > "$FILE"
fi
ls -l "$FILE"
for fields in one element; do
  echo "== fields: $fields"
  /usr/bin/time -v "$RBFLOAD" "$FILE" -F "$fields" > /tmp/rbfvol_bench.out 2> /tmp/rbfvol_bench.time
  cat /tmp/rbfvol_bench.out
  peak_kb=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' /tmp/rbfvol_bench.time)
  data_mib=$(awk '/^data/ { print $2 }' /tmp/rbfvol_bench.out)
  awk -v p="$peak_kb" -v d="$data_mib" 'BEGIN { printf "peak RSS  %.1f MiB = %.2f x data\n", p / 1024, p / 1024 / d }'
done
