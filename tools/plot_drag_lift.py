#!/usr/bin/python3
"""The lift of a dragged intruder against the drag speed, from several `drag` runs.

usage: /usr/bin/python3 tools/plot_drag_lift.py --out FIG.png [--table TABLE.csv] [--from P] [--title T] DRAG_OUT ...

Each DRAG_OUT is an output directory of the `drag` program (summary.json with motion "drag",
trajectory.csv). Left: the rise against the horizontal path travelled, sum |x(t_k+1) - x(t_k)|,
both in mean diameters d. Right: the lift per 10 d dragged (the least-squares slope of the rise
against the path over path >= P d, default 20, past the start-up) against the speed, beside the
cavity model's A_min = sqrt(g D / 2). --table writes the same numbers as CSV (speed, Froude number
v^2 / (g D), path, final rise, slope, depth at the start and end). Every file is written atomically;
bad input is one line on stderr and exit 1, with no file written.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)


def refuse(message):
    sys.exit("plot_drag_lift: " + message)


def read_run(directory, start):
    """The run's speed, physics and its rise against the path, in d; the slope beyond `start` d."""
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            summary = json.load(f)
        p = summary["parameters"]
        if p.get("motion") != "drag":
            refuse(f"{directory}: not a drag run (motion {p.get('motion')!r}); give the drag program's --out")
        d = p["physics"]["mean_diameter"]
        xs, rise, depth = [], [], []
        with open(os.path.join(directory, "trajectory.csv"), newline="") as f:
            for r in csv.DictReader(f):
                xs.append(float(r["x"]))
                rise.append(float(r["rise"]) / d)
                depth.append(float(r["depth"]) / d)
        path = talus_figures.path_travelled(xs, d)
    except (OSError, KeyError, ValueError, json.JSONDecodeError) as e:
        refuse(f"{directory}: {'missing ' if isinstance(e, KeyError) else ''}{e}")
    if not path:
        refuse(f"{directory}: trajectory.csv has no samples")
    beyond = [(s, y) for s, y in zip(path, rise) if s >= start]
    if len(beyond) < 3 or beyond[-1][0] - beyond[0][0] <= 0:
        refuse(f"{directory}: the drag travels {path[-1]:.3g} d, too short for a slope beyond --from {start:g} d")
    ms = sum(s for s, _ in beyond) / len(beyond)
    my = sum(y for _, y in beyond) / len(beyond)
    slope = sum((s - ms) * (y - my) for s, y in beyond) / sum((s - ms) ** 2 for s, _ in beyond)
    physics = p["physics"]
    return {"speed": p["speed"], "g": physics["gravity"], "D": physics["intruder_diameter"], "path": path, "rise": rise,
            "depth": depth, "slope": slope}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="drag output directories")
    ap.add_argument("--out", required=True)
    ap.add_argument("--table")
    ap.add_argument("--from", dest="start", type=float, default=20.0, help="the slope is taken over path >= this [d]")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    if not (args.start >= 0 and math.isfinite(args.start)):
        refuse(f"--from: must be finite and not negative, got {args.start:g}")
    runs = sorted((read_run(r, args.start) for r in args.runs), key=lambda r: abs(r["speed"]))

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.3))
    for k, r in enumerate(runs):
        left.plot(r["path"], r["rise"], color=plt.cm.viridis(k / max(1, len(runs) - 1)), label=f"v = {r['speed']:g} m/s")
    left.axvline(args.start, color="0.6", lw=0.8, ls=":")
    left.set_xlabel("horizontal path dragged [d]")
    left.set_ylabel("rise [d]")
    left.grid(alpha=0.3)
    left.legend(fontsize=8, loc="upper left")
    speeds = [abs(r["speed"]) for r in runs]
    right.plot(speeds, [10 * r["slope"] for r in runs], "o-", color="tab:blue")
    a_min = math.sqrt(runs[0]["g"] * runs[0]["D"] / 2)
    right.axvline(a_min, color="tab:red", ls="--", lw=1, label=f"A_min = sqrt(g D / 2) = {a_min:.2f} m/s")
    right.axhline(0, color="0.3", lw=0.6)
    right.set_xlabel("drag speed |v| [m/s]")
    right.set_ylabel(f"lift per 10 d dragged [d] (path >= {args.start:g} d)")
    right.grid(alpha=0.3)
    right.legend(fontsize=8)
    if args.title:
        fig.suptitle(args.title, fontsize=10)
    fig.tight_layout()

    lines = ["speed,froude,path_d,final_rise_d,lift_per_10d,depth_start_d,depth_end_d"]
    for r in runs:
        froude = r["speed"] ** 2 / (r["g"] * r["D"])
        lines.append(",".join(f"{v:.6g}" for v in (r["speed"], froude, r["path"][-1], r["rise"][-1], 10 * r["slope"],
                                                   r["depth"][0], r["depth"][-1])))
    talus_figures.save_atomically(fig, args.out, 150)
    if args.table:
        talus_figures.write_text_atomically(args.table, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
