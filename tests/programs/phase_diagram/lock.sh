#!/usr/bin/env bash
# lock.sh PHASE_DIAGRAM BED WORK: a run whose run.lock names a live process is left to it (not run,
# pending in results.csv, the lock untouched); a lock whose process is gone is taken over (the run
# is made and its lock removed).
set -euo pipefail
tool=$1 bed=$2 work=$3
args=(--bed "$bed" --amplitudes 0.1 --frequencies 5 --duration 0.004 --dt 5e-7 --sample-every 5e-4 --out "$work")
rm -rf "$work"
mkdir -p "$work/runs/A0.1_f5_s0"
lock=$work/runs/A0.1_f5_s0/run.lock
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

sleep 60 & holder=$!
trap 'kill $holder 2>/dev/null || true' EXIT
echo "$holder $(hostname)" >"$lock"
"$tool" "${args[@]}" 2>"$work/held.err"
grep -q "^phase_diagram: A0.1_f5_s0 is being run by process $holder on $(hostname); left to it" "$work/held.err" ||
  fail "no 'left to it' line: $(cat "$work/held.err")"
[[ ! -e $work/runs/A0.1_f5_s0/summary.json ]] || fail "a held run was made"
[[ $(cat "$lock") == "$holder $(hostname)" ]] || fail "the holder's lock was changed"
[[ $(sed -n 2p "$work/results.csv") == 0.1,5,0,nan,nan,pending,* ]] || fail "held run not pending: $(cat "$work/results.csv")"

kill $holder; wait $holder 2>/dev/null || true  # the holder is gone: its lock is stale
"$tool" "${args[@]}" --quiet
[[ -f $work/runs/A0.1_f5_s0/summary.json ]] || fail "a stale lock was not taken over"
[[ ! -e $lock ]] || fail "the lock was left behind after the run"
[[ $(sed -n 2p "$work/results.csv") != *pending* ]] || fail "results.csv still pending after the run"
[[ $status -eq 0 ]] && echo "lock: a live holder's run is left to it; a stale lock is taken over"
exit $status
