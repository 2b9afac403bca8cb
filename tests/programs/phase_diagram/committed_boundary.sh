#!/usr/bin/env bash
# committed_boundary.sh WORK: tools/boundary.py on the committed full-scale runs
# (docs/figures/science/boundary/sweep) gives the committed table.csv and crossings.csv byte for
# byte, so the numbers quoted from them cannot drift from the data.
set -uo pipefail
work=$1
root=$(cd "$(dirname "$0")/../../.." && pwd)
data=$root/docs/figures/science/boundary
[[ -x /usr/bin/python3 ]] || { echo "SKIP: no /usr/bin/python3"; exit 77; }
rm -rf "$work"
mkdir -p "$work"
/usr/bin/python3 "$root/tools/boundary.py" --table "$work/table.csv" --crossings "$work/crossings.csv" "$data/sweep" > /dev/null ||
  { echo "FAIL: boundary.py failed" >&2; exit 1; }
status=0
for f in table.csv crossings.csv; do
  cmp "$data/$f" "$work/$f" || { echo "FAIL: $f differs from the committed one:" >&2; diff "$data/$f" "$work/$f" >&2; status=1; }
done
[[ $status -eq 0 ]] && echo "committed boundary: table.csv and crossings.csv recomputed from the runs: $(sed -n 2p "$work/crossings.csv")"
exit $status
