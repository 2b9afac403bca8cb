#!/usr/bin/env bash
# finished_meanwhile.sh PHASE_DIAGRAM BED WORK: a run that another invocation finishes after this
# one made its list is skipped when this one reaches it, not made again. Invocation A (runs f = 2
# then 5 Hz) is stopped while it runs the first; B makes the second; A, continued, skips it.
set -euo pipefail
tool=$1 bed=$2 work=$3
common=(--bed "$bed" --amplitudes 0.1 --dt 5e-7 --sample-every 5e-4 --out "$work" --progress-every 1e9)
rm -rf "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

"$tool" "${common[@]}" --frequencies 2,5 --duration 0.1 --threads 1 2>"$work.a.err" &
a=$!
trap 'kill -CONT $a 2>/dev/null || true; kill $a 2>/dev/null || true' EXIT
for _ in $(seq 1 3000); do [[ -e $work/runs/A0.1_f2_s0/run.lock ]] && break; sleep 0.01; done
kill -STOP $a
[[ ! -e $work/runs/A0.1_f2_s0/summary.json ]] || fail "A finished its first run before it could be stopped"
"$tool" "${common[@]}" --frequencies 5 --duration 0.1 --quiet  # B
cp "$work/runs/A0.1_f5_s0/summary.json" "$work.b-summary.json"
kill -CONT $a
wait $a || fail "A failed: $(cat "$work.a.err")"
grep -q "^phase_diagram: A0.1_f5_s0 was finished by another invocation meanwhile; skipped" "$work.a.err" ||
  fail "A did not say it skipped B's run: $(cat "$work.a.err")"
cmp -s "$work/runs/A0.1_f5_s0/summary.json" "$work.b-summary.json" || fail "A made B's run again"
[[ $(grep -c ',pending,' "$work/results.csv") -eq 0 ]] || fail "A's results.csv has a pending run: $(cat "$work/results.csv")"
[[ $status -eq 0 ]] && echo "finished meanwhile: the run another invocation made is skipped, not redone"
exit $status
