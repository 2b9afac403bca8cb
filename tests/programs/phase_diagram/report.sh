#!/usr/bin/env bash
# report.sh WORK: docs/reproduction.md is what tools/report.py computes from the committed data and
# docs/reproduction.in.md; a report with one number changed, or a template naming a field that is
# not computed, fails the check; its rank correlation gives hand-worked values.
set -uo pipefail
work=$1
root=$(cd "$(dirname "$0")/../../.." && pwd)
[[ -x /usr/bin/python3 ]] || { echo "SKIP: no /usr/bin/python3"; exit 77; }
rm -rf "$work"
mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
out=$(/usr/bin/python3 "$root/tools/report.py" --check 2>&1) || fail "the committed report: $out"
# One number changed: the first "± " error in the report gets another digit.
sed '0,/± 0\.\([0-9]\)/s//± 0.9\1/' "$root/docs/reproduction.md" > "$work/changed.md"
cmp -s "$root/docs/reproduction.md" "$work/changed.md" && fail "the test did not change a number"
err=$(/usr/bin/python3 "$root/tools/report.py" --check --report "$work/changed.md" 2>&1 >/dev/null)
[[ $? -ne 0 && $err == *"changed.md is not what tools/report.py computes"* ]] || fail "a changed number passed: $err"
{ cat "$root/docs/reproduction.in.md"; echo "{{no_such_field}}"; } > "$work/template.md"
err=$(/usr/bin/python3 "$root/tools/report.py" --check --template "$work/template.md" 2>&1 >/dev/null)
[[ $? -ne 0 && $err == *"names fields that are not computed: no_such_field"* ]] || fail "an unknown field passed: $err"
# Spearman's rho against values worked by hand: a swap of two middle ranks, ties, a reversal, all ties.
rho=$(cd "$root/tools" && /usr/bin/python3 -c 'import report as r; print(" ".join("%.6f" % r.rank_correlation(*c) for c in (
    ([1, 2, 3, 4], [1, 3, 2, 4]), ([1, 2, 3, 4], [1, 1, 2, 3]), ([1, 2.5, 5, 8], [9, 4, 3, 2]), ([1, 2, 3], [5, 5, 5]))))')
[[ $rho == "0.800000 0.948683 -1.000000 nan" ]] || fail "rank correlations: $rho (0.8, 4.5 / sqrt(22.5), -1, nan)"
[[ $status -eq 0 ]] && echo "report: docs/reproduction.md recomputed from the committed data; a changed number and an unknown field are caught"
exit $status
