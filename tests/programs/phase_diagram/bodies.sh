#!/usr/bin/env bash
# bodies.sh PHASE_DIAGRAM BED WORK: --disc-masses and --resettle make DIR/bed-resettled.data once
# (the runs' masses, settled again), the runs use it and say so in summary.json, a rerun reuses
# it; --lock-rotation keeps the intruder from turning; each change is a run of its own (its key).
set -euo pipefail
tool=$1 bed=$2 work=$3
rm -rf "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
run=(--amplitudes 0.3 --frequencies 10 --duration 0.01 --integrator verlet-implicit --dt 1e-5 --sample-every 1e-3)
json() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# Disc masses: the resettled bed's intruder is 6 times lighter (the mean disc keeps its mass).
err=$("$tool" --bed "$bed" "${run[@]}" --disc-masses --out "$work/disc" 2>&1 >/dev/null)
[[ $err == *"settling "*" again with the runs' bodies"* && $err == *"settled in "* ]] || fail "no resettle report: $err"
[[ $(head -n 1 "$work/disc/bed-resettled.data") == "talus phase_diagram resettled bed source="*" mass_factor=1 disc_masses=1" ]] ||
  fail "title: $(head -n 1 "$work/disc/bed-resettled.data")"
summary=$work/disc/runs/A0.3_f10_s0/summary.json
[[ $(json "$summary" "' '.join(str(j['bodies'][k]) for k in ('disc_masses', 'resettled', 'lock_rotation'))") == "True True False" ]] ||
  fail "summary bodies: $(json "$summary" "j.get('bodies')")"
mass=$(json "$summary" "round(j['bodies']['intruder_mass'] / (1000 * 3.141592653589793 * 0.03**2 * 0.02 / 3), 12)")
[[ $mass == 1.0 ]] || fail "disc intruder mass / (rho pi R^2 2d/3) = $mass"
cp "$work/disc/results.csv" "$work/first.csv"
err=$("$tool" --bed "$bed" "${run[@]}" --disc-masses --out "$work/disc" 2>&1 >/dev/null)
[[ $err != *"settling"* ]] || fail "the rerun settled again: $err"
[[ $err == *"1 already finished, 0 to do"* ]] || fail "the rerun did not find its run: $err"
cmp -s "$work/disc/results.csv" "$work/first.csv" || fail "the rerun changed results.csv"

# --resettle --mass-factor 2: the file holds the doubled mass, the theory the same mass (not 4 M).
"$tool" --bed "$bed" "${run[@]}" --mass-factor 2 --resettle --out "$work/heavy" --quiet 2>/dev/null
heavy=$(json "$work/heavy/runs/A0.3_f10_s0/summary.json" "j['bodies']['intruder_mass']")
[[ $(json "$work/heavy/theory.json" "round(j['M'] / $heavy, 12)") == 1.0 ]] || fail "theory M is not the resettled mass $heavy"
# Against the same factor without --resettle (the old test: the bed settled for M): another run.
err=$("$tool" --bed "$bed" "${run[@]}" --mass-factor 2 --out "$work/heavy" 2>&1 >/dev/null)
[[ $err == *"0 already finished, 1 to do"* ]] || fail "the unsettled 2 M run was taken for the resettled one: $err"

# --lock-rotation: the intruder's omega is 0 in every sample (trajectory column omega).
"$tool" --bed "$bed" "${run[@]}" --lock-rotation --out "$work/lock" --quiet 2>/dev/null
turns=$(/usr/bin/python3 - "$work/lock/runs/A0.3_f10_s0/trajectory.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(len(rows), max(abs(float(r["omega"])) for r in rows))
PY
)
[[ $turns == "11 0.0" ]] || fail "locked intruder: samples, max |omega| = $turns"
"$tool" --bed "$bed" "${run[@]}" --out "$work/free" --quiet 2>/dev/null
free=$(/usr/bin/python3 -c "import csv,sys; print(max(abs(float(r['omega'])) for r in csv.DictReader(open(sys.argv[1]))) > 1e-3)" \
  "$work/free/runs/A0.3_f10_s0/trajectory.csv")
[[ $free == True ]] || fail "the free intruder does not turn: the lock test would not see a change"
# --centred-strokes: x spans [x0 - A/w, x0 + A/w] (A = 0.3 m/s, f = 10 Hz: A/w = 4.77 mm) over two periods,
# the summary says so, and the run is not the paper's run of the same (A, f).
centred=(--amplitudes 0.3 --frequencies 10 --duration 0.2 --integrator verlet-implicit --dt 1e-5 --sample-every 1e-3)
"$tool" --bed "$bed" "${centred[@]}" --centred-strokes --out "$work/centred" --quiet 2>/dev/null
span=$(/usr/bin/python3 - "$work/centred/runs/A0.3_f10_s0/trajectory.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
x = [float(r["x"]) - float(rows[0]["x"]) for r in rows]
reach = 0.3 / (2 * math.pi * 10)
print(round(min(x) / reach, 2), round(max(x) / reach, 2))
PY
)
[[ $span == "-1.0 1.0" ]] || fail "centred strokes span $span A/w, not -1 to 1"
[[ $(json "$work/centred/runs/A0.3_f10_s0/summary.json" "j.get('centred_strokes')") == True ]] || fail "the summary does not say centred"
err=$("$tool" --bed "$bed" "${centred[@]}" --out "$work/centred" 2>&1 >/dev/null)
[[ $err == *"0 already finished, 1 to do"* ]] || fail "the paper's strokes were taken for the centred run: $err"
[[ $status -eq 0 ]] && echo "bodies: disc masses and resettled masses made once, reused, their own runs; a locked intruder never turns; centred strokes span -A/w..A/w"
exit $status
