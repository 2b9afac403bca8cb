#!/usr/bin/env bash
# collect.sh PHASE_DIAGRAM BED WORK: --collect writes results.csv from the finished runs of a grid
# without running anything: a finished run's row is the row of the sweep that made it, a run not
# yet made is `pending` (NaN rates; the step and duration it is to run at), and no run is started
# (no summary, no checkpoint appears).
set -euo pipefail
tool=$1 bed=$2 work=$3
common=(--bed "$bed" --amplitudes 0.1 --dt 5e-7 --sample-every 5e-4)
args=("${common[@]}" --duration 0.004 --quiet)
rm -rf "$work"
"$tool" "${args[@]}" --frequencies 5 --out "$work"
finished_row=$(sed -n 2p "$work/results.csv")
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

"$tool" "${args[@]}" --frequencies 5,2 --collect --out "$work"
[[ $(wc -l <"$work/results.csv") -eq 3 ]] || fail "results.csv should have a header and 2 rows:$(cat "$work/results.csv")"
[[ $(sed -n 2p "$work/results.csv") == "$finished_row" ]] || fail "the finished run's row changed: $(sed -n 2p "$work/results.csv")"
pending_row=$(sed -n 3p "$work/results.csv")
[[ $pending_row == 0.1,2,0,nan,nan,pending,* && $pending_row == *,A0.1_f2_s0 ]] || fail "pending row: $pending_row"
planned() { cut -d, -f16,17 <<<"$1"; }  # dt, duration
[[ $(planned "$pending_row") == "$(planned "$finished_row")" ]] ||
    fail "the pending row's step and duration $(planned "$pending_row"), the run's $(planned "$finished_row")"
[[ ! -e $work/runs/A0.1_f2_s0 ]] || fail "--collect started the pending run"

# A run made with other parameters (here the duration) is not this grid's: pending too.
"$tool" "${common[@]}" --frequencies 5 --duration 0.006 --collect --out "$work" 2>"$work/collect.err"
[[ $(sed -n 2p "$work/results.csv") == 0.1,5,0,nan,nan,pending,* ]] || fail "a run of another duration was collected"
[[ $(planned "$(sed -n 2p "$work/results.csv")") == 5e-07,0.006 ]] ||
    fail "the pending row should plan 5e-07 s for 0.006 s: $(sed -n 2p "$work/results.csv")"
grep -q "0 of 1 runs finished, 1 pending" "$work/collect.err" || fail "summary line: $(cat "$work/collect.err")"
[[ $status -eq 0 ]] && echo "collect: finished row kept, pending rows written, nothing run"
exit $status
