#!/usr/bin/python3
"""talus against LAMMPS on the same bed and drive: two ensembles of the oscillating intruder.

usage: /usr/bin/python3 tools/lammps_vs_talus.py --bed BED.data --amplitude A --frequency F
           --duration T --seeds K --out DIR [--build build] [--integrator verlet-implicit]
           [--lammps-dt 5e-7] [--kick 0.01] [--jobs 2] [--lmp lmp] [--talus-contact paper|lammps-granular]

talus: `phase_diagram --seeds K` (seed 0 the bed as saved, seeds 1..K-1 kicked) into DIR/talus;
with --talus-contact lammps-granular talus runs LAMMPS's law (the deck's constant normal dashpot)
into DIR/talus-lammps-granular, the control that splits a difference into law and code.
LAMMPS: tools/lammps-intruder.in (its law and how it differs from the paper's are in the deck's
header) for seeds 0..K-1 (seed 0 as saved, the others with LAMMPS's own random kicks of the same
size), DIR/lammps/seed_<k>.txt. Both ensembles' initial rise rates are (y(T) - y(0)) / T, as
talus's summary defines it. Writes DIR/comparison.csv: per code the seeds n, the mean rate and its
standard error (d/s, d = 0.01 m), then the difference LAMMPS - talus, the combined error and
z = difference / combined error (|z| < 2: agreement within two combined standard errors). Runs
already done (their files present) are not run again, so an interrupted comparison continues.
"""
import argparse
import concurrent.futures
import csv
import gzip
import hashlib
import io
import json
import math
import os
import subprocess
import sys

import talus_figures  # tools/, next to this script

D = 0.01
HERE = os.path.dirname(os.path.abspath(__file__))


def fail(message):
    sys.exit("lammps_vs_talus.py: " + message)


def lammps_rate(path, duration):
    """(y(T) - y(0)) / T of a LAMMPS trajectory (t x y vx vy omega_z lines; gzipped when it ends in
    .gz) in m/s, or None when it stops before `duration`."""
    rows = []
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t "):
                continue
            parts = line.split()
            if len(parts) == 6:
                rows.append([float(v) for v in parts])
    if not rows or rows[-1][0] < duration * (1 - 1e-9):
        return None  # unfinished
    return (rows[-1][2] - rows[0][2]) / rows[-1][0]


def run_lammps(a, seed, out):
    target = os.path.join(out, "seed_%d.txt" % seed)
    if os.path.exists(target) and lammps_rate(target, a.duration) is not None:
        return target
    partial = target + ".partial"
    command = [a.lmp, "-in", os.path.join(HERE, "lammps-intruder.in"), "-log", "none", "-screen", "none",
               "-var", "data", os.path.abspath(a.bed), "-var", "amplitude", repr(a.amplitude), "-var", "frequency", repr(a.frequency),
               "-var", "duration", repr(a.duration), "-var", "dt", repr(a.lammps_dt), "-var", "seed", str(seed),
               "-var", "kick", repr(a.kick), "-var", "out", os.path.abspath(partial),
               "-var", "every", str(max(1, round(1e-3 / a.lammps_dt)))]
    done = subprocess.run(command, cwd=out, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        fail("LAMMPS seed %d failed (exit %d): %s" % (seed, done.returncode, done.stderr.strip().splitlines()[-1:] or ""))
    os.replace(partial, target)
    return target


mean_se = talus_figures.mean_se


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bed", required=True)
    ap.add_argument("--amplitude", type=float, required=True)
    ap.add_argument("--frequency", type=float, required=True)
    ap.add_argument("--duration", type=float, required=True)
    ap.add_argument("--seeds", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--build", default=os.path.join(os.path.dirname(HERE), "build"))
    ap.add_argument("--integrator", default="verlet-implicit", choices=["gear", "verlet-implicit"])
    ap.add_argument("--lammps-dt", type=float, default=5e-7)
    ap.add_argument("--kick", type=float, default=0.01)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--talus-contact", default="paper", choices=["paper", "lammps-granular"])
    a = ap.parse_args()
    if not os.path.isfile(a.bed):
        fail("--bed: cannot read '%s'" % a.bed)
    if a.seeds < 2:
        fail("--seeds: at least 2 (an ensemble's error needs two), got %d" % a.seeds)
    if not (a.duration > 0 and a.lammps_dt > 0 and a.jobs >= 1):
        fail("--duration, --lammps-dt must be positive and --jobs at least 1")
    tool = os.path.join(a.build, "bin", "phase_diagram")
    if not os.access(tool, os.X_OK):
        fail("--build: %s is not built (cmake --build %s --target phase_diagram)" % (tool, a.build))
    os.makedirs(os.path.join(a.out, "lammps"), exist_ok=True)
    # LAMMPS's runs are reused only for the same inputs (talus's are keyed by phase_diagram); the
    # bed by its contents, wherever it lies (a record of an older version names its path: not compared).
    with open(a.bed, "rb") as f:
        bed_sha256 = hashlib.sha256(f.read()).hexdigest()
    inputs = {"bed_sha256": bed_sha256, "amplitude": a.amplitude, "frequency": a.frequency, "duration": a.duration,
              "lammps_dt": a.lammps_dt, "kick": a.kick}
    record = os.path.join(a.out, "lammps", "inputs.json")
    if os.path.exists(record):
        with open(record) as f:
            before = json.load(f)
        changed = [k for k in inputs if before.get(k) != inputs[k] and not (k == "bed_sha256" and k not in before and "bed" in before)]
        if changed:
            fail("--out: %s holds LAMMPS runs of other inputs (%s); choose another --out" %
                 (a.out, ", ".join("%s %s, now %s" % (k, before.get(k), inputs[k]) for k in changed)))
    else:
        talus_figures.write_text_atomically(record, json.dumps(inputs, indent=1) + "\n")

    talus_dir = os.path.join(a.out, "talus" if a.talus_contact == "paper" else "talus-" + a.talus_contact)
    # talus first, then LAMMPS, each on all --jobs (talus's runs are the short ones).
    talus = subprocess.run([tool, "--bed", a.bed, "--amplitudes", repr(a.amplitude), "--frequencies", repr(a.frequency),
                            "--duration", repr(a.duration), "--initial-window", repr(a.duration), "--seeds", str(a.seeds),
                            "--kick", repr(a.kick), "--integrator", a.integrator, "--contact", a.talus_contact, "--threads", str(a.jobs),
                            "--quiet", "--out", talus_dir])
    if talus.returncode != 0:
        fail("phase_diagram failed (exit %d)" % talus.returncode)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        lammps_files = list(pool.map(lambda k: run_lammps(a, k, os.path.join(a.out, "lammps")), range(a.seeds)))

    lammps_rates = [lammps_rate(f, a.duration) / D for f in lammps_files]
    talus_rates = []
    for k in range(a.seeds):
        path = os.path.join(talus_dir, "runs", "A%s_f%s_s%d" % (format_number(a.amplitude), format_number(a.frequency), k), "summary.json")
        with open(path) as f:
            j = json.load(f)
        talus_rates.append(j["initial_rise_rate"] / D)
    mt, st = mean_se(talus_rates)
    ml, sl = mean_se(lammps_rates)
    combined = math.hypot(st, sl)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["amplitude", "frequency", "duration", "talus_integrator", "talus_contact", "seeds", "talus_mean_d_per_s", "talus_se", "lammps_mean_d_per_s",
                "lammps_se", "difference", "combined_se", "z"])
    w.writerow([a.amplitude, a.frequency, a.duration, a.integrator, a.talus_contact, a.seeds, "%.5g" % mt, "%.3g" % st, "%.5g" % ml, "%.3g" % sl,
                "%.4g" % (ml - mt), "%.3g" % combined, "%.3g" % ((ml - mt) / combined if combined > 0 else float("nan"))])
    talus_figures.write_text_atomically(os.path.join(a.out, "comparison.csv" if a.talus_contact == "paper" else "comparison-" + a.talus_contact + ".csv"),
                 out.getvalue())
    sys.stdout.write(out.getvalue())


def format_number(v):
    """The run names' number format (phase_diagram: shortest text that reads back the same)."""
    text = repr(float(v))
    return text[:-2] if text.endswith(".0") else text


if __name__ == "__main__":
    main()
