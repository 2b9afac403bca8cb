#!/usr/bin/env bash
# boundary.sh WORK: tools/boundary.py on hand-made ensembles of known statistics: rates
# r = 3 (f0(A) - f) d/s plus Gaussian noise of 0.5 d/s, 6 seeds per point, with the boundary at
# A omega0 = 176 m/s^2 for A = 2, 3, 4 m/s. It must find each f0 within 3 of its standard errors,
# errors near the expected 0.5 / sqrt(6) / (3 sqrt(4 points)) = 0.034 Hz (the bootstrap over 6
# seeds gives about sqrt(5/6) of it, and its own scatter is ~30 %), A omega0 constant (p > 0.01) and
# f0 not constant (p < 1e-6); an amplitude that never sinks gets no crossing.
set -euo pipefail
work=$1
py=/usr/bin/python3
[[ -x $py ]] || { echo "SKIP: no /usr/bin/python3"; exit 77; }
root=$(cd "$(dirname "$0")/../../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
"$py" - "$work/sweep" <<'PY'
import json, math, os, random, sys
rng = random.Random(7)
for A, freqs in ((2.0, range(11, 17)), (3.0, range(7, 13)), (4.0, range(5, 11)), (1.0, range(2, 6))):
    f0 = 176.0 / (2 * math.pi * A) if A > 1.0 else 50.0
    for f in freqs:
        for seed in range(6):
            rate = 3.0 * (f0 - f) + rng.gauss(0.0, 0.5)  # d/s
            d = os.path.join(sys.argv[1], "runs", "A%g_f%g_s%d" % (A, f, seed))
            os.makedirs(d)
            json.dump({"amplitude": A, "frequency": f, "seed": seed, "status": "still_moving", "initial_rise_rate": rate * 0.01},
                      open(os.path.join(d, "summary.json"), "w"))
PY
"$py" "$root/tools/boundary.py" --table "$work/table.csv" --crossings "$work/crossings.csv" --bootstrap 1000 "$work/sweep" > /dev/null
"$py" - "$work/crossings.csv" <<'PY'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
blank = rows.index([])
crossing = {float(r[0]): r for r in rows[1:blank]}
tests = {r[0]: r for r in rows[blank + 2:]}
fail = []
assert crossing[1.0][1] == "no change of sign", crossing[1.0]
for A in (2.0, 3.0, 4.0):
    f0, se = float(crossing[A][1]), float(crossing[A][2])
    true = 176.0 / (2 * math.pi * A)
    if abs(f0 - true) > 3 * se: fail.append("A = %g: f0 %.4g, expected %.4g +- 3 x %.2g" % (A, f0, true, se))
    if not 0.015 < se < 0.07: fail.append("A = %g: standard error %.3g Hz, expected ~0.03" % (A, se))
if float(tests["A_omega0"][5]) < 0.01: fail.append("A omega0 judged not constant: %s" % tests["A_omega0"])
if float(tests["f0"][5]) > 1e-6: fail.append("f0 judged constant: %s" % tests["f0"])
if fail:
    sys.exit("FAIL: " + "; ".join(fail))
print("boundary.py: f0 = %s Hz at A = 2, 3, 4; A omega0 p = %s, f0 p = %s" %
      (", ".join(crossing[A][1] + " +- " + crossing[A][2] for A in (2.0, 3.0, 4.0)), tests["A_omega0"][5], tests["f0"][5]))
PY
