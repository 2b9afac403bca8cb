#!/usr/bin/env bash
# threads.sh VARIANTS BED WORK: the table of a short run on BED is the same, wall times aside, at
# --threads 1 and --threads 2 (the library's thread partition gives the serial bits).
set -euo pipefail
tool=$1 bed=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
args=(--bed "$bed" --amplitude 0.2 --frequency 10 --duration 0.002 --quiet)
for t in 1 2; do
  "$tool" "${args[@]}" --threads $t --out "$work/threads$t.csv" >/dev/null
  cut -d, -f1-10 "$work/threads$t.csv" >"$work/threads$t.table"  # wall_time (the last column) left out
done
[[ $(wc -l <"$work/threads1.table") -eq 6 ]] || { echo "FAIL: expected a header and 5 rows: $(cat "$work/threads1.csv")" >&2; exit 1; }
if ! diff "$work/threads1.table" "$work/threads2.table" >&2; then
  echo "FAIL: --threads 2 changed the results" >&2
  exit 1
fi
echo "variants: --threads 1 and 2 give the same table"
