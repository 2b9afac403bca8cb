#!/usr/bin/env bash
# lammps_vs_talus.sh BUILD BED WORK: tools/lammps_vs_talus.py on a tiny bed, 2 seeds, 0.005 s: both
# ensembles run and are compared (finite means, errors and z); LAMMPS's intruder follows the
# prescribed v_x = A sin(2 pi f t) (within 1e-9 m/s at every sample: tools/lammps-intruder.in) with
# y and rotation free (both change); the talus bed stays at rest under the deck's law; a second
# call runs nothing again. Skipped (77) without lmp,
# except where CI=true (CI installs it).
set -uo pipefail
build=$1 bed=$(realpath "$2") work=$3
root=$(cd "$(dirname "$0")/../../.." && pwd)
if ! command -v lmp > /dev/null; then
  [[ ${CI:-} == true ]] && { echo "FAIL: no lmp (tools/install-deps installs it)" >&2; exit 1; }
  echo "SKIP: no lmp"; exit 77
fi
rm -rf "$work"
args=(--bed "$bed" --amplitude 0.2 --frequency 5 --duration 0.005 --seeds 2 --out "$work" --build "$build")
/usr/bin/python3 "$root/tools/lammps_vs_talus.py" "${args[@]}" > "$work.out" || { echo "FAIL: the comparison failed" >&2; exit 1; }
/usr/bin/python3 - "$work" <<'PY' || exit 1
import csv, math, os, sys
work = sys.argv[1]
row = list(csv.DictReader(open(os.path.join(work, "comparison.csv"))))[0]
for key in ("talus_mean_d_per_s", "talus_se", "lammps_mean_d_per_s", "lammps_se", "z"):
    if not math.isfinite(float(row[key])):
        sys.exit("FAIL: %s = %s" % (key, row[key]))
for seed in (0, 1):
    rows = [list(map(float, l.split())) for l in open(os.path.join(work, "lammps", "seed_%d.txt" % seed)) if l[0].isdigit()]
    worst = max(abs(r[3] - 0.2 * math.sin(2 * math.pi * 5 * r[0])) for r in rows)
    if worst > 1e-9:
        sys.exit("FAIL: seed %d: LAMMPS's v_x departs from A sin(omega t) by %.3g m/s" % (seed, worst))
    if rows[-1][2] == rows[0][2] or all(r[5] == rows[0][5] for r in rows):
        sys.exit("FAIL: seed %d: the intruder's y or rotation does not move" % seed)
print("lammps_vs_talus: talus %s +- %s d/s, LAMMPS %s +- %s d/s (z = %s); LAMMPS v_x = A sin(omega t) within 1e-9 m/s"
      % (row["talus_mean_d_per_s"], row["talus_se"], row["lammps_mean_d_per_s"], row["lammps_se"], row["z"]))
PY
# At rest: the talus bed stays at rest under the deck's law (A = 0). Without the deck's wall
# modulus correction the intruder rose 44 um in 20 ms here.
(cd "$work" && lmp -in "$root/tools/lammps-intruder.in" -log none -screen none -var data "$bed" -var amplitude 0 -var frequency 5 \
   -var duration 0.005 -var dt 5e-7 -var seed 0 -var kick 0 -var out "$work/rest.txt" -var every 1000) || { echo "FAIL: the rest run" >&2; exit 1; }
/usr/bin/python3 - "$work/rest.txt" <<'PY' || exit 1
import sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l[0].isdigit()]
drift = max(abs(r[2] - rows[0][2]) for r in rows)
if drift > 1e-8:
    sys.exit("FAIL: the bed is not at rest in LAMMPS: the intruder moves %.3g m in %.3g s" % (drift, rows[-1][0]))
print("at rest in LAMMPS: the intruder moves %.2g m in %.3g s" % (drift, rows[-1][0]))
PY
# talus with LAMMPS's law (--talus-contact lammps-granular) runs beside, into its own folder and table.
/usr/bin/python3 "$root/tools/lammps_vs_talus.py" "${args[@]}" --talus-contact lammps-granular > /dev/null ||
  { echo "FAIL: the comparison with talus on LAMMPS's law failed" >&2; exit 1; }
[[ -s $work/comparison-lammps-granular.csv && -d $work/talus-lammps-granular/runs ]] || { echo "FAIL: no lammps-granular table" >&2; exit 1; }
grep -q '"contact": "lammps-granular"' "$work"/talus-lammps-granular/runs/*_s0/summary.json || { echo "FAIL: the runs do not name their law" >&2; exit 1; }
# Another drive into the same --out is refused (LAMMPS's runs would be reused for it).
err=$(/usr/bin/python3 "$root/tools/lammps_vs_talus.py" "${args[@]/#0.2/0.3}" 2>&1)
[[ $? -ne 0 && $err == *"holds LAMMPS runs of other inputs (amplitude 0.2, now 0.3)"* ]] || { echo "FAIL: other inputs reused: $err" >&2; exit 1; }
before=$(stat -c %Y "$work/lammps/seed_0.txt" "$work/lammps/seed_1.txt")
sleep 1
/usr/bin/python3 "$root/tools/lammps_vs_talus.py" "${args[@]}" > /dev/null || { echo "FAIL: the second call failed" >&2; exit 1; }
[[ $(stat -c %Y "$work/lammps/seed_0.txt" "$work/lammps/seed_1.txt") == "$before" ]] || { echo "FAIL: LAMMPS ran again" >&2; exit 1; }
