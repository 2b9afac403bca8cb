#!/usr/bin/env bash
# kill_resume.sh PHASE_DIAGRAM BED WORK: a one-run sweep killed with SIGKILL after the run's first
# in-flight checkpoint, then rerun with the same command, must continue the run from that
# checkpoint (not start over) and write results.csv and trajectory.csv byte-identical to an
# uninterrupted sweep.
set -euo pipefail
tool=$1 bed=$2 work=$3
args=(--bed "$bed" --amplitudes 0.1 --frequencies 5 --duration 0.06 --dt 5e-7 --sample-every 1e-3
      --checkpoint-every 0.004)
rm -rf "$work"
mkdir -p "$work"
"$tool" "${args[@]}" --quiet --out "$work/full"

"$tool" "${args[@]}" --quiet --out "$work/killed" &
pid=$!
checkpoint=$work/killed/runs/A0.1_f5_s0/run.checkpoint
for _ in $(seq 1200); do
  [[ -f $checkpoint ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[[ -f $work/killed/results.csv ]] && { echo "FAIL: the sweep finished before it was killed (lengthen --duration)" >&2; exit 1; }
[[ -f $checkpoint ]] || { echo "FAIL: no in-flight checkpoint before the kill" >&2; exit 1; }

"$tool" "${args[@]}" --out "$work/killed" 2>"$work/rerun.err"
grep -q "A0.1_f5_s0 continues from its checkpoint at t = " "$work/rerun.err" ||
  { echo "FAIL: the rerun did not continue from the checkpoint:" >&2; cat "$work/rerun.err" >&2; exit 1; }
status=0
cmp "$work/full/results.csv" "$work/killed/results.csv" || status=1
cmp "$work/full/runs/A0.1_f5_s0/trajectory.csv" "$work/killed/runs/A0.1_f5_s0/trajectory.csv" || status=1
[[ ! -e $checkpoint ]] || { echo "FAIL: the finished run's checkpoint was left behind" >&2; status=1; }
[[ $status -eq 0 ]] && echo "kill/resume: results.csv and trajectory.csv identical; $(grep continues "$work/rerun.err")"
exit $status
