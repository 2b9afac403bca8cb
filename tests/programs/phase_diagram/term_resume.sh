#!/usr/bin/env bash
# term_resume.sh PHASE_DIAGRAM BED WORK: SIGTERM in the middle of a run: the run saves its state
# where it is (between two periodic checkpoints), the sweep says so and exits 143; the same
# command then continues the run from there and writes results.csv and trajectory.csv
# byte-identical to an uninterrupted sweep.
set -uo pipefail
tool=$1 bed=$2 work=$3
args=(--bed "$bed" --amplitudes 0.1 --frequencies 5 --duration 0.06 --dt 5e-7 --sample-every 1e-3
      --checkpoint-every 0.004)
rm -rf "$work"
mkdir -p "$work"
"$tool" "${args[@]}" --quiet --out "$work/full" || { echo "FAIL: the uninterrupted sweep" >&2; exit 1; }

"$tool" "${args[@]}" --quiet --out "$work/stopped" 2> "$work/stopped.err" &
pid=$!
checkpoint=$work/stopped/runs/A0.1_f5_s0/run.checkpoint
for _ in $(seq 1200); do
  [[ -f $checkpoint ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
kill -TERM "$pid"
wait "$pid"
rc=$?
[[ -f $work/stopped/results.csv ]] && { echo "FAIL: the sweep finished before the signal (lengthen --duration)" >&2; exit 1; }
[[ $rc -eq 143 ]] || { echo "FAIL: exit status $rc, expected 143: $(cat "$work/stopped.err")" >&2; exit 1; }
line=$(tail -1 "$work/stopped.err")
[[ $line =~ ^phase_diagram:\ interrupted\ by\ SIGTERM:\ 1\ run\(s\)\ in\ flight\ saved\ their\ checkpoints\ \(A0.1_f5_s0\ at\ t\ =\ [0-9.e-]+\ s\)\;\ run\ the\ same\ command\ to\ continue$ ]] ||
  { echo "FAIL: unexpected message: $line" >&2; exit 1; }

"$tool" "${args[@]}" --out "$work/stopped" 2> "$work/rerun.err" || { echo "FAIL: the rerun: $(cat "$work/rerun.err")" >&2; exit 1; }
grep -q "A0.1_f5_s0 continues from its checkpoint at t = " "$work/rerun.err" ||
  { echo "FAIL: the rerun did not continue from the checkpoint:" >&2; cat "$work/rerun.err" >&2; exit 1; }
status=0
cmp "$work/full/results.csv" "$work/stopped/results.csv" || status=1
cmp "$work/full/runs/A0.1_f5_s0/trajectory.csv" "$work/stopped/runs/A0.1_f5_s0/trajectory.csv" || status=1
[[ $status -eq 0 ]] && echo "SIGTERM/resume: $line; results identical; $(grep continues "$work/rerun.err")"
exit $status
