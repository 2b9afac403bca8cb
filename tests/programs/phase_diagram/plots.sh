#!/usr/bin/env bash
# plots.sh PHASE_DIAGRAM BED WORK PYTHON TOOLS_DIR: the plot scripts on a tiny sweep write every
# figure they promise as a whole PNG, and bad input is one line and a non-zero exit, no file.
set -euo pipefail
tool=$1 bed=$2 work=$3 python=$4 tools=$5
rm -rf "$work"
"$tool" --bed "$bed" --amplitudes 0.1,0.3 --frequencies 5,2 --duration 0.004 --dt 5e-7 --sample-every 5e-4 \
  --quiet --out "$work/sweep"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
is_png() { [[ -s $1 && $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]; }

"$python" "$tools/plot_phase_diagram.py" "$work/sweep" --out "$work/fig" --title "plots.sh" >/dev/null
for f in phase_diagram rate_vs_a_omega rise_curves settling_depth; do
  is_png "$work/fig/$f.png" || fail "plot_phase_diagram.py did not write $f.png"
done

"$python" "$tools/plot_bounds_by_amplitude.py" --out "$work/bounds.png" "tiny sweep, e = 0.996=$work/sweep/theory.json" >/dev/null
is_png "$work/bounds.png" || fail "plot_bounds_by_amplitude.py did not write bounds.png"

# --theory --out writes the estimates, with the tolerances they used, for the plot (the fixture's
# rates give a boundary of both kinds at A = 1 and 2 m/s).
"$tool" --theory --theory-results "$(dirname "$bed")/g_c_results.csv" --rise-tolerance 0.001 --out "$work/theory" >/dev/null
grep -q '"rise_tolerance": 0.001' "$work/theory/theory.json" || fail "theory.json lacks the rise tolerance"
grep -q '"f_rise": 15' "$work/theory/theory.json" && fail "--rise-tolerance 0.001 should move f_rise off 15 Hz"
"$python" "$tools/plot_bounds_by_amplitude.py" --out "$work/bounds2.png" "fixture=$work/theory/theory.json" >/dev/null
is_png "$work/bounds2.png" || fail "plot_bounds_by_amplitude.py did not write bounds2.png"

# Rise curves: many runs (the legend beside the plot), and bad input in one line with no file.
traj=$(ls "$work"/sweep/runs/*/trajectory.csv | head -n 1)
curves=()
for k in $(seq 1 12); do curves+=("run $k=$traj"); done
"$python" "$tools/plot_rise_curves.py" --out "$work/rise.png" --title "12 curves" "${curves[@]}" >/dev/null
is_png "$work/rise.png" || fail "plot_rise_curves.py did not write rise.png"
for spec in "$traj" "missing=$work/none.csv" "header=$work/sweep/results.csv"; do
  if err=$("$python" "$tools/plot_rise_curves.py" --out "$work/bad-rise.png" "$spec" 2>&1); then
    fail "plot_rise_curves.py accepted '$spec'"
  fi
  [[ $err == "plot_rise_curves: "* && $(wc -l <<<"$err") -eq 1 ]] || fail "plot_rise_curves message for '$spec': $err"
done
[[ ! -e $work/bad-rise.png ]] || fail "a refused rise plot left bad-rise.png"
# Against the horizontal path travelled: needs the x column (a t,rise file is refused in one line).
"$python" "$tools/plot_rise_curves.py" --out "$work/rise-path.png" --against path "run=$traj" >/dev/null
is_png "$work/rise-path.png" || fail "plot_rise_curves.py --against path did not write rise-path.png"
cut -d, -f1,4 "$traj" > "$work/t-rise.csv"
"$python" "$tools/plot_rise_curves.py" --out "$work/t-rise.png" "t only=$work/t-rise.csv" >/dev/null || fail "a t,rise file was refused against t"
if err=$("$python" "$tools/plot_rise_curves.py" --out "$work/bad-path.png" --against path "t only=$work/t-rise.csv" 2>&1); then
  fail "plot_rise_curves.py --against path accepted a file without x"
fi
[[ $err == "plot_rise_curves: "*"missing column"*"x"* && $(wc -l <<<"$err") -eq 1 && ! -e $work/bad-path.png ]] ||
  fail "plot_rise_curves --against path without x: $err"

# Bad input: no LABEL=, and a theory.json without the per-amplitude estimates.
if err=$("$python" "$tools/plot_bounds_by_amplitude.py" --out "$work/bad.png" "$work/sweep/theory.json" 2>&1); then
  fail "a sweep without LABEL= was accepted"
fi
[[ $err == "plot_bounds_by_amplitude: '$work/sweep/theory.json': expected LABEL=THEORY_JSON" ]] || fail "message: $err"
echo '{"f_c": 9.04}' >"$work/old.json"
if err=$("$python" "$tools/plot_bounds_by_amplitude.py" --out "$work/bad.png" "old=$work/old.json" 2>&1); then
  fail "a theory.json without g_c_by_amplitude was accepted"
fi
[[ $err == *"no g_c_by_amplitude"* && $(wc -l <<<"$err") -eq 1 ]] || fail "message: $err"
[[ ! -e $work/bad.png ]] || fail "a refused plot left bad.png"
[[ $status -eq 0 ]] && echo "plots: every figure written, bad input refused"
exit $status
