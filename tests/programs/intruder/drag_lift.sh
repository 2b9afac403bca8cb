#!/usr/bin/env bash
# drag_lift.sh PYTHON TOOLS_DIR WORK [DRAG_OUT]: tools/plot_drag_lift.py on two hand-made drags of
# known lift (0.3 d and -0.1 d per 10 d beyond 20 d; a different start-up before it) gives those
# slopes, the Froude numbers and the figure; an oscillating run's directory, a missing one and a bad
# --from are refused in one line with no file. DRAG_OUT (a real drag's output) must plot too.
set -euo pipefail
python=$1 tools=$2 work=$3 real=${4:-}
rm -rf "$work"
mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
is_png() { [[ -s $1 && $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]; }

make_run() {  # DIR MOTION SPEED LIFT_PER_D: x = 0.5 + v t; rise 0.2 d - 0.01 path up to 20 d, then LIFT_PER_D more a d
  mkdir -p "$1"
  printf '{"parameters": {"motion": "%s", "speed": %s, "physics": {"mean_diameter": 0.01, "gravity": 9.81, "intruder_diameter": 0.06}}}\n' \
    "$2" "$3" > "$1/summary.json"
  "$python" - "$1/trajectory.csv" "$3" "$4" <<'PY'
import sys
out, v, lift = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
with open(out, "w") as f:
    f.write("t,x,y,rise,vx,vy,omega,depth\n")
    for k in range(801):
        t = k * 1e-3
        path = abs(v) * t / 0.01
        rise = (0.2 - 0.01 * path if path < 20 else lift * (path - 20)) * 0.01
        f.write(f"{t},{0.5 + v * t},{0.3 + rise},{rise},{v},0,0,{0.37 - rise}\n")
PY
}
make_run "$work/v0.5" drag 0.5 0.03
make_run "$work/v1" drag -1 -0.01
make_run "$work/oscillating" oscillating 0.5 0.03

table=$("$python" "$tools/plot_drag_lift.py" --out "$work/lift.png" --table "$work/lift.csv" --title "drag_lift.sh" "$work/v1" "$work/v0.5")
is_png "$work/lift.png" || fail "plot_drag_lift.py did not write lift.png"
[[ $(cat "$work/lift.csv") == "$table" ]] || fail "--table differs from what was printed"
"$python" - "$work/lift.csv" <<'PY' || status=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
want = [(0.5, 0.25 / (9.81 * 0.06), 40.0, 0.6, 0.3), (-1.0, 1.0 / (9.81 * 0.06), 80.0, -0.6, -0.1)]
assert [float(r["speed"]) for r in rows] == [w[0] for w in want], "rows not sorted by |speed|: %s" % rows
for r, (v, froude, path, rise, lift) in zip(rows, want):
    for key, value in (("froude", froude), ("path_d", path), ("final_rise_d", rise), ("lift_per_10d", lift)):
        if abs(float(r[key]) - value) > 1e-4 * max(1.0, abs(value)):
            sys.exit("FAIL: v = %g: %s = %s, expected %g" % (v, key, r[key], value))
PY

for bad in "$work/oscillating" "$work/none" "--from|-1|$work/v1"; do
  IFS='|' read -r -a arguments <<<"$bad"
  rm -f "$work/bad.png"
  if err=$("$python" "$tools/plot_drag_lift.py" --out "$work/bad.png" "${arguments[@]}" 2>&1); then
    fail "plot_drag_lift.py accepted $bad"
  fi
  [[ $err == "plot_drag_lift: "* && $(wc -l <<<"$err") -eq 1 ]] || fail "plot_drag_lift message for $bad: $err"
  [[ -e $work/bad.png ]] && fail "plot_drag_lift.py wrote a figure for $bad"
done

if [[ -n $real ]]; then
  "$python" "$tools/plot_drag_lift.py" --from 0 --out "$work/real.png" "$real" >/dev/null || fail "a real drag does not plot"
  is_png "$work/real.png" || fail "plot_drag_lift.py did not write real.png"
fi
[[ $status -eq 0 ]] && echo "plot_drag_lift: slopes, Froude numbers, table and figure as expected; bad input refused"
exit $status
