#!/usr/bin/env bash
# prepare_bed.sh INTRUDER WORK: a small settled bed in WORK/bed.data.
set -euo pipefail
tool=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
"$tool" --particles 250 --width 20 --depth 5 --frequency 10 --duration 0 --save-bed "$work/bed.data" \
  --out "$work/prep" --quiet --no-plots
test -s "$work/bed.data"
