#!/usr/bin/env bash
# blow_up.sh INTRUDER WORK: a disc thrown at the floor at 20 m/s overlaps it beyond the bound a
# few hundred steps in (a bed whose discs overlap at the start is refused at load instead:
# overlapping_bed.sh); the run stops with a diagnostic naming step and particle, writes the last
# good state, exits non-zero. Then the last good state is resumable: `--resume OUT/last_good.checkpoint` (same flags) is accepted
# (a refused file exits 2 with a `--resume:` line), continues from that state and, the run being
# deterministic, fails again at the same step (exit 1) with the same last good state and the same
# partial trajectory, byte for byte.
set -uo pipefail
tool=$1 work=$2
out="$work/blow"
rm -rf "$out"
# Disc 1 given v_y = -20 m/s (the checksum lines dropped: a deliberate edit).
awk '/^# talus/ { next }
     /^Velocities/ { velocities = NR }
     velocities && NR == velocities + 2 { $3 = -20 }
     { print }' "$work/bed.data" > "$work/thrown.data"
err=$("$tool" --bed "$work/thrown.data" --frequency 10 --duration 0.01 --quiet --no-plots --out "$out" 2>&1)
rc=$?
echo "$err"
line=$(printf '%s\n' "$err" | grep -v '^intruder: warning: ')
[[ $rc -ne 0 ]] || { echo "FAIL: exit status 0" >&2; exit 1; }
[[ $line =~ ^intruder:\ simulation\ failed:\ step\ [0-9]+\ \(t\ =\ .*\ s\):\ particle\ id\ [0-9]+\ \(index\ [0-9]+\)\ overlaps ]] ||
  { echo "FAIL: diagnostic does not name step and particle" >&2; exit 1; }
[[ $line == *last_good.checkpoint* ]] || { echo "FAIL: no last good state named" >&2; exit 1; }
test -s "$out/last_good.checkpoint" && test -s "$out/last_good.vtp" || { echo "FAIL: last good state not written" >&2; exit 1; }
[[ ! -e $out/trajectory.csv && ! -e $out/summary.json ]] || { echo "FAIL: a failed run left final outputs" >&2; exit 1; }
echo "blow-up: exit $rc, last good state written"

out="$work/blow-resume"
rm -rf "$out"
args=(--bed "$work/thrown.data" --frequency 10 --duration 0.01 --sample-every 1e-4 --quiet --no-plots --out "$out")
failure_step() { printf '%s\n' "$1" | grep -v '^intruder: warning: ' | sed -nE 's/^intruder: simulation failed: step ([0-9]+) .*\(step ([0-9]+), t = .*/\1 \2/p'; }
err=$("$tool" "${args[@]}" 2>&1)
rc=$?
read -r step good <<<"$(failure_step "$err")"
[[ $rc -eq 1 && -n $step && $good -gt 0 ]] ||
  { echo "FAIL: the thrown disc did not fail mid-run (exit $rc, step '$step', last good step '$good'): $err" >&2; exit 1; }
cp "$out/last_good.checkpoint" "$work/thrown_last_good.checkpoint"
cp "$out/trajectory.csv.partial" "$work/thrown_trajectory.partial"
again=$("$tool" "${args[@]}" --resume "$out/last_good.checkpoint" 2>&1)
rc=$?
[[ $rc -ne 2 && $again != *--resume:* ]] || { echo "FAIL: --resume of last_good.checkpoint refused (exit $rc): $again" >&2; exit 1; }
read -r step2 good2 <<<"$(failure_step "$again")"
[[ $rc -eq 1 && $step2 == "$step" && $good2 == "$good" ]] ||
  { echo "FAIL: the resumed run did not fail at step $step again (exit $rc): $again" >&2; exit 1; }
cmp "$work/thrown_last_good.checkpoint" "$out/last_good.checkpoint" || { echo "FAIL: another last good state" >&2; exit 1; }
cmp "$work/thrown_trajectory.partial" "$out/trajectory.csv.partial" || { echo "FAIL: another partial trajectory" >&2; exit 1; }
echo "blow-up: failed at step $step (last good step $good); --resume of last_good.checkpoint accepted, failed at step $step2 again (exit $rc), same last good state and partial trajectory"
