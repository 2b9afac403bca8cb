#!/usr/bin/env bash
# interrupt_resume.sh INTRUDER WORK: SIGTERM, SIGINT and SIGHUP stop a run with a checkpoint (by
# default OUT/run.checkpoint), a message saying how to resume, and exit 128 + n; `--resume FILE`
# alone, from another folder and on another thread count, finishes it byte-identical to an
# uninterrupted run and removes the default checkpoint; a flag that changes the run is refused,
# naming it; a second run on a busy --out is refused; a new run into an earlier run's --out clears
# that run's outputs, or refuses when it holds an interrupted run.
set -uo pipefail
tool=$(realpath "$1") work=$(realpath "$2")/interrupt
rm -rf "$work"
mkdir -p "$work"
cp "$(dirname "$work")/bed.data" "$work/bed.data"
base=(--bed "$work/bed.data" --frequency 10 --sample-every 1e-3 --snapshots 3 --no-plots)
args=("${base[@]}" --duration 0.2)
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# start_run OUT: a run in the background (--checkpoint-every alone: to OUT/run.checkpoint); waits
# for its first checkpoint.
start_run() {
  local out=$1
  "$tool" "${args[@]}" --checkpoint-every 0.01 --out "$out" 2> "$out.err" &
  pid=$!
  for _ in $(seq 1200); do
    [[ -f $out/run.checkpoint ]] && return 0
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  fail "the run in $out did not start (or ended early): $(cat "$out.err")"
  return 1
}

"$tool" "${args[@]}" --out "$work/run" --quiet
mv "$work/run" "$work/full"

for signal in TERM INT HUP; do
  case $signal in TERM) code=143 ;; INT) code=130 ;; HUP) code=129 ;; esac
  rm -rf "$work/run"
  start_run "$work/run" || continue
  kill -s "$signal" "$pid"
  wait "$pid"
  rc=$?
  last=$(tail -1 "$work/run.err")
  [[ $rc -eq $code ]] || fail "SIG$signal: exit status $rc, expected $code"
  [[ $last =~ ^intruder:\ interrupted\ by\ SIG$signal\ at\ t\ =\ .*\ s\ \(step\ [0-9]+\ of\ 400000\)\;\ the\ run\ is\ saved\ in\ $work/run/run.checkpoint:\ continue\ it\ with\ intruder\ --resume\ $work/run/run.checkpoint$ ]] ||
    fail "SIG$signal: unexpected last line: $last"
  [[ -s $work/run/run.checkpoint ]] || { fail "SIG$signal: no checkpoint"; continue; }
  echo "ok   SIG$signal: exit $rc: $last"
done

# A flag given again with another value is refused, naming it; the checkpoint stays usable.
err=$("$tool" --resume "$work/run/run.checkpoint" --frequency 7 2>&1)
rc=$?
[[ $rc -eq 2 && $err == "intruder: --frequency: the interrupted run was started with --frequency 10; "* ]] || fail "--frequency 7 on resume: exit $rc: $err"
err=$("$tool" --resume "$work/run/run.checkpoint" --vtk-every 0.01 2>&1)
rc=$?
[[ $rc -eq 2 && $err == "intruder: --vtk-every: the interrupted run was started without it; "* ]] || fail "--vtk-every on resume: exit $rc: $err"

# A new run into the interrupted run's folder is refused (it would lose the run).
err=$("$tool" "${args[@]}" --out "$work/run" --quiet 2>&1)
rc=$?
[[ $rc -eq 2 && $err == "intruder: --out: '$work/run' holds an interrupted run: continue it with intruder --resume $work/run/run.checkpoint, or delete that file to start over" ]] ||
  fail "new run into an interrupted run's --out: exit $rc: $err"

# --resume FILE alone, from another folder, on 2 threads.
(cd / && "$tool" --resume "$work/run/run.checkpoint" --threads 2 --quiet) || fail "--resume alone: exit $?"
for f in trajectory.csv snapshots/index.csv snapshots/snapshot_00.csv snapshots/snapshot_02.csv; do
  cmp -s "$work/full/$f" "$work/run/$f" || fail "$f differs from the uninterrupted run's"
done
[[ ! -e $work/run/run.checkpoint ]] || fail "the default checkpoint was kept after the run completed"
left=$(ls -A "$work/run" | grep -E '\.partial$|\.tmp-' || true)
[[ -z $left ]] || fail "temporary files left: $left"
grep -q '^1,' "$work/run/snapshots/index.csv" && ! grep -q 'e+' "$work/run/snapshots/index.csv" ||
  fail "snapshots/index.csv: k and step are not written as integers: $(cat "$work/run/snapshots/index.csv")"

# A hidden temporary of a killed writer (a pid that no longer exists) is removed at the next start.
sleep 30 & gone=$!
kill "$gone"; wait "$gone" 2>/dev/null
touch "$work/run/.summary.json.tmp-$gone-0"
# One run per --out: a second one is refused at once, naming --out and the first run's pid.
start_run "$work/run" && {
  [[ ! -e $work/run/.summary.json.tmp-$gone-0 ]] || fail "a stale temporary file was kept"
  [[ -s $work/run/run.checkpoint ]] || fail "--checkpoint-every without --checkpoint wrote no OUT/run.checkpoint"
  err=$("$tool" "${args[@]}" --out "$work/run" 2>&1)
  rc=$?
  [[ $rc -eq 2 && $err == "intruder: --out: '$work/run' is in use by another run (pid $pid): wait for it to finish or choose another --out" ]] ||
    fail "second run on a busy --out: exit $rc: $err"
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null
}

# A new run into a finished run's folder clears what the program wrote there (VTK frames of a run
# with --vtk-every among them), and says so; the bed cache stays.
"$tool" "${base[@]}" --duration 0.02 --vtk-every 0.01 --out "$work/reuse" --quiet || fail "the run with VTK frames failed"
[[ -d $work/reuse/vtk && -f $work/reuse/particles.pvd ]] || fail "no VTK frames written"
err=$("$tool" "${base[@]}" --duration 0.02 --out "$work/reuse" 2>&1 >/dev/null)
[[ ! -e $work/reuse/vtk && ! -e $work/reuse/particles.pvd && -f $work/reuse/bed.data ]] || fail "the earlier run's VTK frames were kept"
grep -q "^intruder: cleared the earlier run's outputs in $work/reuse: trajectory.csv, summary.json, particles.pvd, vtk/, snapshots/$" <<< "$err" ||
  fail "no line saying what was cleared: $err"

# --force is part of the run: a run started with it resumes from its file alone. dt = 2.5e-5 s
# resolves the fixture bed's shortest contact with fewer than 50 steps (refused without --force).
rm -rf "$work/forced"
"$tool" "${base[@]}" --duration 2 --dt 2.5e-5 --force --checkpoint-every 0.005 --out "$work/forced" \
  2> "$work/forced.err" &
pid=$!
for _ in $(seq 1200); do [[ -f $work/forced/run.checkpoint ]] && break; kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
kill -TERM "$pid"; wait "$pid"
rc=$?
if [[ $rc -ne 143 ]]; then
  fail "the forced run: exit $rc, expected 143: $(tail -1 "$work/forced.err")"
else
  "$tool" --resume "$work/forced/run.checkpoint" --quiet 2> "$work/forced-resume.err" || fail "--resume alone of a --force run: $(cat "$work/forced-resume.err")"
fi

# --checkpoint inside an --out that the run itself creates.
"$tool" "${base[@]}" --duration 0.002 --out "$work/made" --checkpoint "$work/made/end.checkpoint" --quiet ||
  fail "--checkpoint OUT/FILE with a new --out OUT was refused"
[[ -s $work/made/end.checkpoint ]] || fail "no checkpoint in the new --out"

[[ $failures -eq 0 ]] && echo "interrupt/resume: signals checkpoint and exit 128+n; --resume FILE alone finishes byte-identical; conflicts, busy and interrupted --out refused; earlier outputs cleared"
exit $((failures > 0))
