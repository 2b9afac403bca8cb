#!/usr/bin/env bash
# overlapping_bed.sh INTRUDER SOURCE_BED WORK: a bed file with two discs on one centre, or
# overlapping by 60 % of the smaller radius, is refused at load (intruder::load_bed): exit 2, one
# line naming the file and both atoms, no trajectory or summary written.
set -uo pipefail
tool=$1 source=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
# Atom 2 moved onto atom 1, or beside it at r1 + r2 - 0.6 min(r1, r2); the checksum lines
# dropped (a deliberate edit). Atoms lines have 10 fields, Velocities lines 7.
edit() {  # edit FRACTION-OF-OVERLAP|same OUT
  awk -v how="$1" '/^# talus/ { next }
       NF == 10 && $1 == 1 { x = $5; y = $6; r1 = $3 / 2 }
       NF == 10 && $1 == 2 { r2 = $3 / 2; small = r1 < r2 ? r1 : r2
                             $5 = how == "same" ? x : sprintf("%.17g", x + r1 + r2 - how * small); $6 = y }
       { print }' "$source" > "$2"
}
check() {  # check FILE EXPECTED-TEXT
  local out="$work/out-$(basename "$1" .data)" err rc
  err=$("$tool" --bed "$1" --amplitude 0.1 --duration 0.001 --quiet --no-plots --out "$out" 2>&1)
  rc=$?
  echo "$err"
  [[ $rc -eq 2 ]] || fail "$1: exit $rc, expected 2"
  [[ $(printf '%s\n' "$err" | wc -l) -eq 1 ]] || fail "$1: more than one line"
  [[ $err == "intruder: --bed: $1: $2"* ]] || fail "$1: the line does not name the file and both atoms"
  [[ ! -e $out/trajectory.csv && ! -e $out/trajectory.csv.partial && ! -e $out/summary.json ]] ||
    fail "$1: a refused bed left a trajectory or summary"
}
edit same "$work/coincident.data"
check "$work/coincident.data" "atoms 1 and 2 have the same centre: not a settled bed"
edit 0.6 "$work/overlapping.data"
check "$work/overlapping.data" "atoms 1 and 2 overlap by 60 % of the smaller radius: not a settled bed"
echo "overlapping beds: refused at load, exit 2"
