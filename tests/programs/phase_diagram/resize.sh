#!/usr/bin/env bash
# resize.sh PHASE_DIAGRAM BED WORK: --resize-intruder makes DIR/bed-resized.data once (the bed's
# intruder at the new D, same mass), the runs use it, a rerun reuses it, and the original bed's
# runs are different runs (their key names the bed); a run finished under other settings (another bed,
# another step) is announced as run again and replaced.
set -euo pipefail
tool=$1 bed=$2 work=$3
rm -rf "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
run=(--bed "$bed" --amplitudes 0.1 --frequencies 20 --duration 0.002 --dt 5e-7 --sample-every 5e-4 --out "$work")

err=$("$tool" "${run[@]}" --resize-intruder 0.07 2>&1 >/dev/null)
[[ $err == *"resized in "*" discs removed"* ]] || fail "no resize report: $err"
[[ $(head -n 1 "$work/bed-resized.data") == "talus phase_diagram resized bed source="*" D=0.07" ]] ||
  fail "title: $(head -n 1 "$work/bed-resized.data")"
grep -q '"D": 0.07' "$work/theory.json" || fail "theory.json is not for D = 0.07 m"
cp "$work/results.csv" "$work/first.csv"

err=$("$tool" "${run[@]}" --resize-intruder 0.07 2>&1 >/dev/null)
[[ $err != *"resizing"* ]] || fail "the rerun resized again: $err"
[[ $err == *"1 already finished, 0 to do"* ]] || fail "the rerun did not find its run: $err"
cmp -s "$work/results.csv" "$work/first.csv" || fail "the rerun changed results.csv"

err=$("$tool" "${run[@]}" 2>&1 >/dev/null)
[[ $err == *"0 already finished, 1 to do"* ]] || fail "the original bed's run was taken for the resized one: $err"
[[ $err == *"A0.1_f20_s0: its finished run has other settings; it is run again and replaced"* ]] ||
  fail "no notice that the resized bed's finished run is replaced: $err"

# Another step is other settings too, and the notice names both steps.
err=$("$tool" "${run[@]/5e-7/2.5e-7}" 2>&1 >/dev/null)
[[ $err == *"A0.1_f20_s0: its finished run has other settings (dt 5e-07 s, now 2.5e-07 s); it is run again and replaced"* ]] ||
  fail "no notice naming the two steps: $err"
grep -q '"dt": 2.5e-07' "$work/runs/A0.1_f20_s0/summary.json" || fail "the run was not replaced by the 2.5e-7 s one"
err=$("$tool" "${run[@]/5e-7/2.5e-7}" 2>&1 >/dev/null)
[[ $err != *"run again"* && $err == *"1 already finished, 0 to do"* ]] || fail "a finished run of these settings was redone: $err"
[[ $status -eq 0 ]] && echo "resize: made once, reused, its runs distinct from the original bed's; replaced runs announced"
exit $status
