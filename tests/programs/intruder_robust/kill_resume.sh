#!/usr/bin/env bash
# kill_resume.sh INTRUDER WORK [DRIVE FLAGS...]: an uninterrupted run (WORK/full) against one killed
# with SIGKILL after its first checkpoint and resumed on another thread count (WORK/killed). Every
# output must be byte-identical, the final checkpoint (the final state) included. Both run in
# WORK/run (the first is moved to WORK/full), so that their checkpoints, which record the run's
# flags (--out and --checkpoint among them), can be compared byte for byte. DRIVE FLAGS
# (default --frequency 10) let the drag program run it too.
set -euo pipefail
tool=$1 work=$2
if (( $# > 2 )); then drive=("${@:3}"); else drive=(--frequency 10); fi
args=(--bed "$work/bed.data" "${drive[@]}" --duration 0.08 --sample-every 1e-3 --snapshots 4
      --checkpoint-every 0.01 --vtk-every 0.02 --dump-every 0.02 --quiet --no-plots)
rm -rf "$work/full" "$work/killed" "$work/run" "$work"/*.checkpoint
run=(--out "$work/run" --checkpoint "$work/run.checkpoint")
"$tool" "${args[@]}" "${run[@]}"
mv "$work/run" "$work/full"
mv "$work/run.checkpoint" "$work/full.checkpoint"

"$tool" "${args[@]}" "${run[@]}" &
pid=$!
for _ in $(seq 600); do
  [[ -f $work/run.checkpoint ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if [[ -f $work/run/trajectory.csv ]]; then
  echo "FAIL: the run finished before it was killed (machine too fast for this test: lengthen --duration)" >&2
  exit 1
fi
[[ -f $work/run.checkpoint ]] || { echo "FAIL: no checkpoint before the kill" >&2; exit 1; }
ls "$work/run"/trajectory.csv.partial >/dev/null
"$tool" "${args[@]}" "${run[@]}" --resume "$work/run.checkpoint" --threads 2
mv "$work/run" "$work/killed"
mv "$work/run.checkpoint" "$work/killed.checkpoint"

status=0
for f in trajectory.csv particles.dump particles.pvd snapshots/index.csv; do
  cmp "$work/full/$f" "$work/killed/$f" || status=1
done
for f in "$work"/full/vtk/*.vtp "$work"/full/snapshots/snapshot_*.csv; do
  cmp "$f" "$work/killed/${f#"$work"/full/}" || status=1
done
cmp "$work/full.checkpoint" "$work/killed.checkpoint" || status=1
frames=$(ls "$work"/full/vtk/*.vtp | wc -l)
rows=$(wc -l < "$work/full/trajectory.csv")
[[ $frames -eq 5 ]] || { echo "FAIL: $frames VTK frames, expected 5 (t = 0, 0.02, ..., 0.08)" >&2; status=1; }
[[ $rows -eq 82 ]] || { echo "FAIL: $rows trajectory lines, expected 82" >&2; status=1; }
[[ -z $(ls -A "$work/killed" | grep -E '\.partial$|\.tmp-|^run\.checkpoint$') ]] || { echo "FAIL: temporary files left" >&2; status=1; }
[[ $status -eq 0 ]] && echo "kill/resume: $rows trajectory lines, $frames VTK frames, dump and final checkpoint identical"
exit $status
