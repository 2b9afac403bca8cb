#!/usr/bin/env bash
# wake_table.sh WAKE BED WORK PYTHON TOOLS_DIR FIXTURE_RUN: tools/wake_table.py gives the known
# cavity figures of a hand-made run, reads a real short run, and refuses bad input in one line;
# tools/plot_wake.py draws the same runs.
set -euo pipefail
wake=$1 bed=$2 work=$3 python=$4 tools=$5 fixture=$6
rm -rf "$work"
mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

# The fixture: at rest 0.2 pi R^2 (fraction 0.1 of a 2 pi R^2 region), 0.8 at T/4, peak 1.0 at
# 0.35 T, 0.6 at the turn (the last sample with v_x > 0; half of the 0.8 opened above rest refilled;
# the next sample, the region on the other side, has 0.25); a larger second-half
# value (0.9) is not the outward stroke's peak.
row=$("$python" "$tools/wake_table.py" "fx=$fixture" | tail -n 1)
[[ $row == "| fx | 1, 10 | 63 | 0.20 | 0.80 | 1.00 at 0.35 T | 0.60 at 0.45 T | 50 % | 0.50 | +0.20 |" ]] || fail "fixture row: $row"

# --rates: the mean over the finished seeds of the run's A, f (pending rows and other points ignored);
# "-" for a run the sweep does not have.
printf '%s\n' amplitude,frequency,seed,initial_rise_rate,final_rise,status 1,10,0,-0.002,0,settled 1,10,1,-0.004,0,settled \
  1,10,2,nan,nan,pending 2,10,0,0.05,0,settled >"$work/results.csv"
row=$("$python" "$tools/wake_table.py" --rates "$work/results.csv" "fx=$fixture" | tail -n 1)
[[ $row == *"| +0.20 | -0.30 |" ]] || fail "--rates row: $row"
printf '%s\n' amplitude,frequency,seed,initial_rise_rate,final_rise,status 2,10,0,0.05,0,settled >"$work/other.csv"
row=$("$python" "$tools/wake_table.py" --rates "$work/other.csv" "fx=$fixture" | tail -n 1)
[[ $row == *"| +0.20 | - |" ]] || fail "--rates row without the point: $row"

"$wake" --bed "$bed" --amplitude 0.1 --frequency 20 --duration 0.05 --samples-per-period 20 --out "$work/short" --quiet
row=$("$python" "$tools/wake_table.py" "short=$work/short" | tail -n 1)
[[ $row == "| short | 0.1, 20 | 13 | "* ]] || fail "short run row: $row"

# Bad input: no LABEL=, a missing run, a run that stops before half a period, a summary without
# the amplitude, a missing --rates.
mkdir -p "$work/cut"
cp "$fixture/summary.json" "$work/cut/"
head -n 6 "$fixture/wake.csv" >"$work/cut/wake.csv"
mkdir -p "$work/nokey"
cp "$fixture/wake.csv" "$work/nokey/"
grep -v '"amplitude"' "$fixture/summary.json" >"$work/nokey/summary.json"
for spec in "$work/short" "missing=$work/none" "cut=$work/cut" "nokey=$work/nokey" "--rates=$work/none.csv"; do
  if err=$("$python" "$tools/wake_table.py" "$spec" "fx=$fixture" 2>&1); then
    fail "wake_table accepted '$spec'"
  fi
  [[ $err == "wake_table: "* && $(wc -l <<<"$err") -eq 1 ]] || fail "message for '$spec': $err"
done
[[ $err == "wake_table: --rates: "* ]] || fail "message for a missing --rates: $err"
err=$("$python" "$tools/wake_table.py" "cut=$work/cut" 2>&1) || true
[[ $err == *"does not hold a whole outward stroke (v_x > 0 from t = 0 to the turn)" ]] || fail "message for the cut run: $err"
err=$("$python" "$tools/wake_table.py" "nokey=$work/nokey" 2>&1) || true
[[ $err == "wake_table: $work/nokey: missing 'amplitude'" ]] || fail "message for the summary without amplitude: $err"

"$python" "$tools/plot_wake.py" --out "$work/wake.png" "fixture=$fixture" "short=$work/short"
[[ -s $work/wake.png && $(head -c 8 "$work/wake.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
  fail "plot_wake.py did not write wake.png"
[[ $status -eq 0 ]] && echo "wake_table: fixture figures exact, short run read, bad input refused; plot_wake drew both"
exit $status
