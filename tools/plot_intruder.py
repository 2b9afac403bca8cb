#!/usr/bin/python3
"""Pictures of an `intruder` run: the rise curve and snapshots of the bed around the intruder.

Usage: /usr/bin/python3 tools/plot_intruder.py OUT_DIR [--only rise|snapshots]

Reads OUT_DIR/trajectory.csv, OUT_DIR/summary.json and OUT_DIR/snapshots/ (written by
`intruder`), and writes OUT_DIR/rise.png and OUT_DIR/snapshots.png (each atomically: a temporary
file renamed into place). Discs are drawn to scale; bed discs are coloured by the band of height
they started in (bands 4 d thick), so mixing shows; the intruder is white with a red rim, as in
the paper's figures 2 and 3. Needs Debian's matplotlib (/usr/bin/python3).
"""

import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [float(r[i]) for r in body] for i, name in enumerate(header)}


def title_of(summary):
    p = summary["parameters"]
    bed = summary["bed"]
    if p.get("motion") == "drag":
        drive = "dragged at v = %g m/s (ramp %g s)" % (p["speed"], p["ramp_time"])
    else:
        drive = "A = %g m/s, f = %g Hz" % (p["amplitude"], p["frequency"])
    return "%s: %d discs, width %g d, bed %.1f d high, intruder %.1f d deep" % (
        drive, bed["particles"], bed["width_d"], bed["bed_height_d"], bed["depth_d"])


def plot_rise(out, summary, trajectory):
    d = summary["parameters"]["physics"]["mean_diameter"]
    t = trajectory["t"]
    rise_d = [r / d for r in trajectory["rise"]]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(t, rise_d, color="tab:blue", lw=1.2, label="rise of the intruder centre")
    window = summary.get("initial_window", 0)
    rate = summary.get("initial_rise_rate", 0)
    if window:
        ax.plot([0, window], [0, rate * window / d], color="tab:red", ls="--", lw=1.2,
                label="initial rise rate %.3g m/s (t <= %.3g s)" % (rate, window))
    # The depth at t = 0: rising by that much brings the centre to the free surface.
    depth_d = summary["bed"]["depth_d"]
    if max(rise_d) > 0.5 * depth_d:
        ax.axhline(depth_d, color="0.5", lw=0.8, ls=":", label="free surface (initial)")
    ax.axhline(0, color="0.3", lw=0.6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("rise [d = %g m]" % d)
    ax.set_title(title_of(summary), fontsize=9)
    ax.text(0.99, 0.02, "status: %s, final rise %.2f d" % (summary.get("status"), summary.get("final_rise", 0) / d),
            transform=ax.transAxes, ha="right", va="bottom", fontsize=8)
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "rise.png"), 150, palette=True)


def plot_snapshots(out, summary):
    index_path = os.path.join(out, "snapshots", "index.csv")
    if not os.path.exists(index_path):
        return False
    index = read_csv(index_path)
    frames = []
    for k, t in zip(index["k"], index["t"]):
        frames.append((t, read_csv(os.path.join(out, "snapshots", "snapshot_%02d.csv" % int(k)))))
    if not frames:
        return False
    d = summary["parameters"]["physics"]["mean_diameter"]
    surface = summary["bed"]["free_surface"]
    # Colour bands from the first frame's heights.
    first = frames[0][1]
    band = {int(i): int(y / (4 * d)) % 2 for i, y in zip(first["id"], first["y"])}
    xs = [x for _, f in frames for x in f["x"]]
    x_lo, x_hi = min(xs) - d, max(xs) + d
    y_lo = min(y for _, f in frames for y in f["y"]) - d
    # Up to a little above the initial free surface, or the intruder's highest point; discs thrown
    # higher are cut off.
    intruder_top = max(y + r for _, f in frames for y, r, i in zip(f["y"], f["radius"], f["intruder"]) if i)
    y_hi = max(surface, intruder_top) + 3 * d
    n = len(frames)
    cols = 2 if n > 3 else n
    rows = (n + cols - 1) // cols
    aspect = (y_hi - y_lo) / (x_hi - x_lo)
    width = 7.0
    fig, axes = plt.subplots(rows, cols, figsize=(width, width / cols * aspect * rows + 0.6 * rows + 0.4),
                             squeeze=False)
    for ax in axes.flat:
        ax.set_axis_off()
    for (t, f), ax in zip(frames, axes.flat):
        ax.set_axis_on()
        xy = list(zip(f["x"], f["y"]))
        diameters = [2 * r for r in f["radius"]]
        colours = []
        for i, intr in zip(f["id"], f["intruder"]):
            if intr:
                colours.append("white")
            else:
                colours.append(("#c9a46b", "#7d6a4f", "#bbbbbb")[band.get(int(i), 2)])
        edge = ["tab:red" if intr else "0.25" for intr in f["intruder"]]
        widths = [1.6 if intr else 0.2 for intr in f["intruder"]]
        ax.add_collection(EllipseCollection(diameters, diameters, [0] * len(diameters), units="xy", offsets=xy,
                                            offset_transform=ax.transData, facecolors=colours, edgecolors=edge,
                                            linewidths=widths))
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(y_lo, y_hi)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title("t = %.3g s" % t, fontsize=8)
    fig.suptitle(title_of(summary), fontsize=8)
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "snapshots.png"), 130, palette=True)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="the intruder output directory")
    parser.add_argument("--only", choices=["rise", "snapshots"])
    args = parser.parse_args()
    with open(os.path.join(args.out, "summary.json")) as f:
        summary = json.load(f)
    if args.only in (None, "rise"):
        plot_rise(args.out, summary, read_csv(os.path.join(args.out, "trajectory.csv")))
        print("wrote", os.path.join(args.out, "rise.png"))
    if args.only in (None, "snapshots"):
        if plot_snapshots(args.out, summary):
            print("wrote", os.path.join(args.out, "snapshots.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
