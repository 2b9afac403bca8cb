#!/usr/bin/env bash
# compare_ensembles.sh PYTHON TOOLS_DIR WORK: tools/compare_ensembles.py on two hand-made ensembles
# of known statistics: rates 1, 2, 3, 4 d/s against 2, 3, 4, 5 (means 2.5 and 3.5, standard errors
# 0.6455 each, z = 1.095), rise curves rate * t; a point only one side holds is left out; a
# directory that is not a sweep is refused in one line with no figure.
set -euo pipefail
python=$1 tools=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

make_run() {  # DIR A F SEED RATE_D_PER_S
  local dir=$1/runs/A$2_f$3_s$4
  mkdir -p "$dir"
  printf '{"amplitude": %s, "frequency": %s, "seed": %s, "status": "rising", "initial_rise_rate": %s}\n' \
    "$2" "$3" "$4" "$(awk "BEGIN{print $5 * 0.01}")" > "$dir/summary.json"
  "$python" - "$dir/trajectory.csv" "$5" <<'PY'
import sys
out, rate = sys.argv[1], float(sys.argv[2])
with open(out, "w") as f:
    f.write("t,x,y,rise,vx,vy,omega,depth\n")
    for k in range(101):
        t = k * 1e-3
        f.write(f"{t},0,0,{rate * t * 0.01},0,0,0,0\n")
PY
}
for s in 0 1 2 3; do
  make_run "$work/a" 2 5 $s $((s + 1))
  make_run "$work/b" 2 5 $s $((s + 2))
done
make_run "$work/a" 2 12 0 1  # only in a: left out

"$python" "$tools/compare_ensembles.py" --out "$work/fig.png" --table "$work/table.csv" A="$work/a" B="$work/b" > "$work/stdout"
[[ -s $work/fig.png && $(head -c 8 "$work/fig.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "no PNG figure"
"$python" - "$work/table.csv" <<'PY' || status=1
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1, f"{len(rows)} rows, expected 1 (the common point)"
r = rows[0]
se = math.sqrt((5 / 3) / 4)
checks = [("n_a", 4), ("rate_a", 2.5), ("se_a", se), ("rate_b", 3.5), ("se_b", se), ("difference", 1.0),
          ("combined_se", math.sqrt(2) * se), ("z", 1.0 / (math.sqrt(2) * se)), ("within_two_se", 1)]
for name, want in checks:
    got = float(r[name])
    if abs(got - want) > 1e-5 * max(1, abs(want)):
        sys.exit(f"FAIL: {name} = {got}, expected {want}")
# Curves rate * t: the mean difference 1 d/s * t is within the bands (2 se t) everywhere.
if float(r["bands_overlap"]) != 1.0:
    sys.exit(f"FAIL: bands_overlap = {r['bands_overlap']}, expected 1")
PY
if "$python" "$tools/compare_ensembles.py" --out "$work/bad.png" A="$work/a" B="$work/nothing" 2> "$work/err"; then
  fail "a directory without runs/ was accepted"
fi
[[ $(wc -l < "$work/err") -eq 1 ]] && grep -q "not a phase_diagram output directory" "$work/err" || fail "refusal: $(cat "$work/err")"
[[ ! -e $work/bad.png ]] || fail "a refused comparison left a figure"
[[ $status -eq 0 ]] && echo "compare_ensembles.sh: all checks passed"
exit "$status"
