#!/usr/bin/env bash
# steps.sh PHASE_DIAGRAM BED WORK: verlet-implicit without --dt runs each amplitude at its own step
# (2e-5 s up to 1 m/s, 1.75e-5 s up to 2 m/s), so a run's key does not depend on the other
# amplitudes of its sweep; a given --dt is every run's, and replaces the runs made at another.
set -euo pipefail
tool=$1 bed=$2 work=$3
rm -rf "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
run=(--bed "$bed" --integrator verlet-implicit --frequencies 20 --duration 0.002 --sample-every 1e-4 --out "$work")
dt_of() { sed -n 's/^ *"dt": \([^,]*\),*$/\1/p' "$work/runs/$1/summary.json"; }

"$tool" "${run[@]}" --amplitudes 0.5,2 2>/dev/null >/dev/null || fail "the mixed sweep failed"
[[ $(dt_of A0.5_f20_s0) == 2e-05 ]] || fail "A = 0.5 m/s ran at $(dt_of A0.5_f20_s0) s, not 2e-5"
[[ $(dt_of A2_f20_s0) == 1.75e-05 ]] || fail "A = 2 m/s ran at $(dt_of A2_f20_s0) s, not 1.75e-5"
grep -q '^0.5,20,0,.*,2e-05,' "$work/results.csv" || fail "results.csv: $(cat "$work/results.csv")"

err=$("$tool" "${run[@]}" --amplitudes 0.5 2>&1 >/dev/null)
[[ $err == *"1 already finished, 0 to do"* ]] || fail "A = 0.5 m/s alone is not the run of the mixed sweep: $err"

err=$("$tool" "${run[@]}" --amplitudes 0.5 --dt 1.75e-5 2>&1 >/dev/null)
[[ $err == *"A0.5_f20_s0: its finished run has other settings (dt 2e-05 s, now 1.75e-05 s); it is run again and replaced"* ]] ||
  fail "a given --dt did not replace the run: $err"
[[ $(dt_of A0.5_f20_s0) == 1.75e-05 ]] || fail "the --dt run is at $(dt_of A0.5_f20_s0) s"
[[ $status -eq 0 ]] && echo "steps: each amplitude at its own step, a given --dt at every run"
exit $status
