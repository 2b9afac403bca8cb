#!/usr/bin/env bash
# bad_flags.sh INTRUDER WORK: each bad flag exits 2 with one stderr line naming it and leaves the
# output directory empty; --force runs a dt the time-step check refuses. Damaged inputs are cut
# or edited from the real ones: a truncated or corrupt checkpoint or bed, a checkpoint without the
# program's records, and another bed of the same size, width and intruder index (one disc moved
# by 1e-9 m) for the checkpoint of the run on the fixture bed.
set -uo pipefail
tool=$1 work=$2
bed_file="$work/bed.data"
cp "$work/full.checkpoint" "$work/corrupt.checkpoint"
printf '\x55' | dd of="$work/corrupt.checkpoint" bs=1 seek=5000 conv=notrunc status=none
head -c $(($(stat -c %s "$work/full.checkpoint") / 2)) "$work/full.checkpoint" > "$work/truncated.checkpoint"
head -c $(($(stat -c %s "$work/bed.data") / 2)) "$work/bed.data" > "$work/truncated_bed.data"
# One digit of disc 8's diameter changed, the checksum line kept.
awk 'NR == 20 { sub(/^8 1 0\.00/, "8 1 0.01") } { print }' "$work/bed.data" > "$work/corrupt_bed.data"
cmp -s "$work/bed.data" "$work/corrupt_bed.data" && { echo "FAIL: corrupt_bed.data not edited" >&2; exit 1; }
# Disc 3 raised by 1e-9 m; the checksum lines dropped (a deliberate edit).
awk '/^# talus/ { next }
     /^Atoms/ { atoms = NR }
     atoms && NR == atoms + 4 { $6 = sprintf("%.17g", $6 + 1e-9) }
     { print }' "$work/bed.data" > "$work/other_bed.data"
# The checkpoint with one record renamed and the checksum recomputed: without intruder.fingerprint
# (refused), and without intruder.arguments (a checkpoint that does not carry its run's flags: they
# must be given again, and the run's fingerprint decides).
rename_record() {  # rename_record FROM TO RECORD NEW-NAME
python3 - "$@" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()[:-8]
old, new = sys.argv[3].encode(), sys.argv[4].encode()
assert old in data and len(old) == len(new)
data = data.replace(old, new)
h = 14695981039346656037  # FNV-1a 64 of every byte before it (io/archive.hpp)
for c in data:
    h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
open(sys.argv[2], "wb").write(data + h.to_bytes(8, "little"))
PY
}
rename_record "$work/full.checkpoint" "$work/no_arguments.checkpoint" intruder.arguments intruder.argumentX
rename_record "$work/no_arguments.checkpoint" "$work/no_record.checkpoint" intruder.fingerprint intruder.fingerprinX
failures=0
case_() {  # case_ NAME FLAG-REGEX ARGS...
  local name=$1 expect=$2
  shift 2
  local out="$work/bad/$name"
  rm -rf "$out"
  local err rc
  local with_bed=()
  [[ -n $bed_file ]] && with_bed=(--bed "$bed_file")
  # A bed prepared before a refusal would take minutes (--preset paper): the timeout fails it.
  err=$(timeout 60 "$tool" "${with_bed[@]}" --frequency 10 --quiet --no-plots --out "$out" "$@" 2>&1 >/dev/null)
  rc=$?
  err=$(printf '%s\n' "$err" | grep -v '^intruder: warning: ')  # the damping-stability warning may precede
  local problem=""
  [[ $rc -eq 2 ]] || problem="exit status $rc, expected 2"
  [[ $(printf '%s\n' "$err" | wc -l) -eq 1 ]] || problem="$problem; not one line"
  [[ $err =~ $expect ]] || problem="$problem; does not match '$expect'"
  [[ -z $(ls -A "$out" 2>/dev/null) ]] || problem="$problem; left files: $(ls -A "$out" | tr '\n' ' ')"
  if [[ -n $problem ]]; then
    echo "FAIL $name: $problem: $err" >&2
    failures=$((failures + 1))
  else
    echo "ok   $name: $err"
  fi
}
case_ zero_every '^intruder: --checkpoint-every: must be positive and finite, got 0$' --duration 0.01 --checkpoint "$work/x.checkpoint" --checkpoint-every 0
case_ negative_vtk '^intruder: --vtk-every: must be positive and finite, got -1$' --duration 0.01 --vtk-every -1
case_ nan_dump '^intruder: --dump-every: must be positive and finite, got nan$' --duration 0.01 --dump-every nan
case_ dump_below_dt '^intruder: --dump-every: must not be shorter than --dt' --duration 0.01 --dump-every 1e-9
case_ checkpoint_dir '^intruder: --checkpoint: directory .* does not exist' --duration 0.01 --checkpoint "$work/no/such/dir/c"
case_ checkpoint_is_dir '^intruder: --checkpoint: .* is a directory' --duration 0.01 --checkpoint "$work"
case_ resume_missing '^intruder: --resume: cannot read' --duration 0.01 --resume "$work/no-such.checkpoint"
case_ resume_corrupt '^intruder: --resume: .*checksum mismatch' --duration 0.15 --resume "$work/corrupt.checkpoint"
case_ resume_foreign '^intruder: --resume: .*not a talus' --duration 0.15 --resume "$work/bed.data"
case_ resume_other_run '^intruder: --resume: .*checkpoint of another run' --duration 0.2 --resume "$work/no_arguments.checkpoint"
# A checkpoint carries its run's flags: one given again must keep its value.
case_ resume_changed_flag '^intruder: --duration: the interrupted run was started with --duration 0.08; --resume FILE continues the run as it was started \(drop --duration\)$' \
  --duration 0.2 --resume "$work/full.checkpoint"
case_ resume_other_out '^intruder: --out: the interrupted run was started with --out .*/run; ' --resume "$work/full.checkpoint"
case_ resume_duration_zero '^intruder: --resume: --duration 0 leaves nothing to continue$' --duration 0 --resume "$work/no_arguments.checkpoint"
case_ resume_truncated "^intruder: --resume: $work/truncated.checkpoint: truncated" --duration 0.15 --resume "$work/truncated.checkpoint"
case_ resume_no_record "^intruder: --resume: $work/no_record.checkpoint: checkpoint record 'intruder.fingerprint': is missing\$" \
  --duration 0.15 --resume "$work/no_record.checkpoint"
full_run=(--duration 0.08 --sample-every 1e-3 --snapshots 4 --checkpoint-every 0.01 --vtk-every 0.02 --dump-every 0.02)
case_ resume_wrong_out "^intruder: --resume: $work/no_arguments.checkpoint: the interrupted run's partial output '.*/trajectory.csv.partial' is missing: give the --out" \
  "${full_run[@]}" --checkpoint "$work/x.checkpoint" --resume "$work/no_arguments.checkpoint"
bed_file="$work/other_bed.data"
case_ resume_other_bed "^intruder: --resume: $work/no_arguments.checkpoint: checkpoint of another run .*the bed of the interrupted run" \
  "${full_run[@]}" --checkpoint "$work/x.checkpoint" --resume "$work/no_arguments.checkpoint"
bed_file="$work/truncated_bed.data"
case_ bed_truncated "^intruder: --bed: $work/truncated_bed.data: truncated" --duration 0.01
bed_file="$work/corrupt_bed.data"
case_ bed_corrupt "^intruder: --bed: $work/corrupt_bed.data: checksum mismatch" --duration 0.01
bed_file="$work/bed.data"
case_ dt_absurd_forced '^intruder: --dt: 0.002 s is not shorter than the shortest contact itself .*not even with --force: recommended dt <= 2.04e-05 s$' \
  --duration 0.01 --dt 2e-3 --sample-every 2e-3 --force
# Without --bed the check runs on the planned bed (smallest disc d (1 - spread)), before preparing it.
bed_file=""
case_ dt_refused_before_preparing '^intruder: --dt: .*recommended dt <= 2.04e-05 s \(--force runs it anyway\)$' --preset paper --dt 9e-5
case_ dt_absurd_before_preparing '^intruder: --dt: 0.002 s is not shorter than the shortest contact itself .*recommended dt <= 2.04e-05 s$' \
  --preset paper --dt 2e-3 --sample-every 2e-3 --force
# A drive whose period spans fewer than 20 steps is refused (f = 10 Hz at dt = 1e-2 s: 10 steps).
case_ drive_unresolved '^intruder: --frequency: f = 10 Hz: its period 1/f spans 10 steps of dt = 0.01 s, fewer than 20; lower f or dt$' \
  --preset paper --dt 1e-2 --sample-every 1e-2 --force
bed_file="$work/bed.data"
case_ dt_refused '^intruder: --dt: .*recommended dt <= .* \(--force runs it anyway\)' --duration 0.01 --dt 9e-5
out="$work/bad/forced"
rm -rf "$out"
if "$tool" --bed "$bed_file" --frequency 10 --quiet --no-plots --out "$out" --duration 0.002 --dt 9e-5 --force 2>"$work/forced.err"; then
  grep -q -- "--force" "$work/forced.err" && echo "ok   forced: $(head -1 "$work/forced.err")" ||
    { echo "FAIL forced: no warning" >&2; failures=$((failures + 1)); }
else
  echo "FAIL forced: --force did not run" >&2
  failures=$((failures + 1))
fi
exit $((failures > 0))
