#!/usr/bin/env python3
"""Checks an intruder (or drag) output directory: the promised files, columns and keys, and their values.

Usage: check_outputs.py OUT [--rows N] [--snapshots K] [--pictures] [--bed-only]
                            [--saved-bed FILE] [--depth D]
Exits 1 with a message naming what is wrong. Standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys

TRAJECTORY_COLUMNS = ["t", "x", "y", "rise", "vx", "vy", "omega"]
SUMMARY_KEYS = ["parameters", "bed", "bed_height", "depth", "wall_time", "status"]
RUN_KEYS = ["initial_rise_rate", "final_rise", "steps_per_s", "steps", "run_wall_time", "initial_window"]


def fail(message):
    print("check_outputs: " + message, file=sys.stderr)
    sys.exit(1)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        fail(path + ": empty")
    header = rows[0]
    try:
        body = [[float(v) for v in r] for r in rows[1:]]
    except ValueError as e:
        fail(path + ": not numeric: %s" % e)
    for k, r in enumerate(body):
        if len(r) != len(header):
            fail("%s: row %d has %d fields for %d columns" % (path, k + 2, len(r), len(header)))
    return header, body


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--rows", type=int)
    ap.add_argument("--snapshots", type=int)
    ap.add_argument("--pictures", action="store_true")
    ap.add_argument("--bed-only", action="store_true")
    ap.add_argument("--saved-bed")
    ap.add_argument("--depth", type=float)
    a = ap.parse_args()

    with open(os.path.join(a.out, "summary.json")) as f:
        s = json.load(f)
    for k in SUMMARY_KEYS:
        if k not in s:
            fail("summary.json lacks '%s'" % k)
    p, bed = s["parameters"], s["bed"]
    drag = p.get("motion") == "drag"
    if p.get("motion") not in ("oscillating", "drag"):
        fail("summary.json parameters: motion %r is not oscillating or drag" % p.get("motion"))
    drive_keys = ["speed", "ramp_time"] if drag else ["amplitude", "frequency"]
    for k in drive_keys + ["duration", "dt", "particles", "width_d", "seed", "threads"]:
        if k not in p:
            fail("summary.json parameters lack '%s'" % k)
    for k in ["particles", "bed_height", "free_surface", "depth", "depth_d", "kinetic_energy_per_particle", "source"]:
        if k not in bed:
            fail("summary.json bed lacks '%s'" % k)
    d = p["physics"]["mean_diameter"]
    if not bed["kinetic_energy_per_particle"] < 1e-15:
        fail("bed kinetic energy per particle %g J is not below 1e-15 J" % bed["kinetic_energy_per_particle"])
    if not (0 < bed["depth"] < bed["bed_height"]):
        fail("depth %g m not inside the bed (height %g m)" % (bed["depth"], bed["bed_height"]))
    if a.depth is not None and abs(bed["depth_d"] - a.depth) > 0.5:
        fail("depth %g d misses the target %g d by more than 0.5 d" % (bed["depth_d"], a.depth))
    if not os.path.exists(os.path.join(a.out, "bed.data")):
        fail("bed.data missing")
    if a.saved_bed and not os.path.exists(a.saved_bed):
        fail(a.saved_bed + " missing")
    leftovers = [n for n in os.listdir(a.out) if ".tmp-" in n or n.endswith(".partial")]
    if leftovers:
        fail("temporary files left behind: %s" % leftovers)

    if a.bed_only:
        if s["status"] != "bed_only":
            fail("status %r, expected 'bed_only'" % s["status"])
        if os.path.exists(os.path.join(a.out, "trajectory.csv")):
            fail("a bed-only run wrote trajectory.csv")
        return 0

    for k in RUN_KEYS:
        if k not in s:
            fail("summary.json lacks '%s'" % k)
    if s["status"] not in ("reached_surface", "settled", "still_moving"):
        fail("status %r is not one of reached_surface/settled/still_moving" % s["status"])
    if not (s["steps_per_s"] > 0 and s["wall_time"] > 0):
        fail("steps_per_s and wall_time must be positive")
    header, rows = read_csv(os.path.join(a.out, "trajectory.csv"))
    for c in TRAJECTORY_COLUMNS:
        if c not in header:
            fail("trajectory.csv lacks column '%s' (header %s)" % (c, header))
    col = {c: [r[header.index(c)] for r in rows] for c in header}
    if a.rows is not None and len(rows) != a.rows:
        fail("trajectory.csv has %d rows, expected %d" % (len(rows), a.rows))
    if col["t"][0] != 0 or col["rise"][0] != 0:
        fail("the first sample must be t = 0 with rise 0")
    def prescribed(t):
        """v_x and x - x0 of the drive at t."""
        if drag:
            v, ramp = p["speed"], p["ramp_time"]
            if t >= ramp:
                return v, v * (t - 0.5 * ramp)
            k = math.pi / ramp
            return 0.5 * v * (1 - math.cos(k * t)), 0.5 * v * (t - math.sin(k * t) / k)
        w = 2 * math.pi * p["frequency"]
        return p["amplitude"] * math.sin(w * t), p["amplitude"] / w * (1 - math.cos(w * t))

    for t, x, y, rise, vx in zip(col["t"], col["x"], col["y"], col["rise"], col["vx"]):
        if abs(rise - (y - col["y"][0])) > 1e-15:
            fail("rise != y - y(0) at t = %g" % t)
        v, dx = prescribed(t)
        if abs(vx - v) > 1e-9:
            fail("vx = %g at t = %g, the drive prescribes %g" % (vx, t, v))
        if abs(x - col["x"][0] - dx) > 1e-12:
            fail("x - x0 = %g at t = %g, the drive prescribes %g" % (x - col["x"][0], t, dx))
    lo, hi = s["stroke"]
    reach = prescribed(p["duration"])[1] if drag else 2 * p["amplitude"] / (2 * math.pi * p["frequency"])
    if abs(lo - (col["x"][0] + min(0, reach))) > 1e-12 or abs(hi - (col["x"][0] + max(0, reach))) > 1e-12:
        fail("stroke %s is not x0 + [0, %g]" % (s["stroke"], reach))
    if drag and s["final_rise"] != col["rise"][-1]:
        fail("a drag's final_rise %g is not the last sample's rise %g" % (s["final_rise"], col["rise"][-1]))
    window = s["initial_window"]
    k = max(i for i, t in enumerate(col["t"]) if t <= window * (1 + 1e-12))
    expected = (col["y"][k] - col["y"][0]) / col["t"][k]
    if abs(s["initial_rise_rate"] - expected) > 1e-12 * max(1.0, abs(expected)):
        fail("initial_rise_rate %g differs from (y(t_w) - y(0)) / t_w = %g" % (s["initial_rise_rate"], expected))
    if a.snapshots is not None:
        ih, irows = read_csv(os.path.join(a.out, "snapshots", "index.csv"))
        if len(irows) != a.snapshots:
            fail("snapshots/index.csv lists %d snapshots, expected %d" % (len(irows), a.snapshots))
        for r in irows:
            sh, srows = read_csv(os.path.join(a.out, "snapshots", "snapshot_%02d.csv" % int(r[0])))
            for c in ["id", "x", "y", "radius", "intruder"]:
                if c not in sh:
                    fail("snapshot lacks column '%s'" % c)
            if sum(row[sh.index("intruder")] for row in srows) != 1:
                fail("a snapshot must hold the intruder exactly once")
    if a.pictures:
        for name in ["rise.png", "snapshots.png"]:
            path = os.path.join(a.out, name)
            if not os.path.exists(path):
                fail(name + " missing")
            with open(path, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    fail(name + " is not a PNG")
    print("check_outputs: %s ok (%d samples, status %s, initial rise rate %g m/s)" % (
        a.out, len(rows), s["status"], s["initial_rise_rate"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
