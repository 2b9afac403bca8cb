#!/usr/bin/env bash
# bed_threads.sh INTRUDER WORK: bed preparation is deterministic across thread counts. The same
# small bed (150 discs, 12 d wide, intruder 5.5 d deep) prepared with --threads 1 and --threads 2
# gives byte-identical bed files (every position, velocity and spin at full precision).
set -euo pipefail
tool=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
for threads in 1 2; do
  "$tool" --particles 150 --width 12 --depth 5.5 --bed-seed 3 --duration 0 --threads "$threads" \
    --save-bed "$work/bed-$threads.data" --out "$work/out-$threads" --quiet --no-plots
  grep -q "\"threads\": $threads" "$work/out-$threads/summary.json" ||
    { echo "FAIL: summary.json does not record --threads $threads" >&2; exit 1; }
done
cmp "$work/bed-1.data" "$work/bed-2.data" || { echo "FAIL: the beds prepared on 1 and 2 threads differ" >&2; exit 1; }
echo "bed preparation: 1 and 2 threads give the same $(wc -c < "$work/bed-1.data")-byte bed file"
