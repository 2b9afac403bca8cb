#!/usr/bin/python3
"""Figures of a phase_diagram sweep (docs/phase_diagram.md).

usage: /usr/bin/python3 tools/plot_phase_diagram.py SWEEP_DIR [--out FIG_DIR] [--g-c 120] [--d 0.01]
                                                 [--trajectory trajectory.csv]

Reads SWEEP_DIR/results.csv, SWEEP_DIR/theory.json and SWEEP_DIR/runs/*/trajectory.csv; writes
  phase_diagram.png    initial rise rate in the (f, A) plane, f_c and A_min lines, A omega = g_c contours,
                       and the sinking and rising boundaries estimated at each amplitude on its own
  rate_vs_a_omega.png  initial rise rate against A omega, every run
  rise_curves.png      rise(t) for A = 2 and A = 4 m/s at every frequency swept
  settling_depth.png   final depth against A and against f (filled: every seed settled; open: not all;
                       a triangle: a seed reached the surface)
"""
import argparse
import collections
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)

BAD = {"stroke_too_wide", "failed", "pending"}


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            if k in ("status", "run"):
                continue
            try:
                r[k] = float(v)
            except ValueError:
                r[k] = math.nan
    return rows


def read_trajectory(path):
    t, rise = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            t.append(float(r["t"]))
            rise.append(float(r["rise"]))
    return t, rise


def mean_by_point(rows, key):
    """Mean of `key` over the seeds of each (A, f) with a valid run."""
    acc = {}
    for r in rows:
        if r["status"] in BAD or math.isnan(r[key]):
            continue
        acc.setdefault((r["amplitude"], r["frequency"]), []).append(r[key])
    return {p: sum(v) / len(v) for p, v in acc.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep")
    ap.add_argument("--out", default=None, help="figure directory (default: the sweep directory)")
    ap.add_argument("--g-c", type=float, default=120.0, help="the paper's g_c [m/s^2] (default 120)")
    ap.add_argument("--d", type=float, default=0.01, help="mean bed diameter [m] for the d units (default 0.01)")
    ap.add_argument("--trajectory", default="trajectory.csv",
                    help="each run's trajectory file in SWEEP_DIR/runs/<run>/ (default trajectory.csv)")
    ap.add_argument("--title", default="", help="a suffix for the figure titles (e.g. the bed size)")
    args = ap.parse_args()
    out = args.out or args.sweep
    os.makedirs(out, exist_ok=True)
    rows = read_rows(os.path.join(args.sweep, "results.csv"))
    theory = {}
    tpath = os.path.join(args.sweep, "theory.json")
    if os.path.exists(tpath):
        with open(tpath) as f:
            theory = json.load(f)
    f_c = theory.get("f_c", 9.04)
    a_min = theory.get("A_min", 0.54)
    g_c_sweep = theory.get("g_c_from_sweep")
    g_c_err = theory.get("g_c_from_sweep_uncertainty")
    d = args.d
    suffix = (" — " + args.title) if args.title else ""
    good = [r for r in rows if r["status"] not in BAD]
    if not good:
        sys.exit("plot_phase_diagram: no finished runs in " + args.sweep)

    # 1. Phase diagram.
    rate = mean_by_point(rows, "initial_rise_rate")
    fs = sorted({p[1] for p in rate})
    As = sorted({p[0] for p in rate})
    vmax = max(abs(v) for v in rate.values()) / d or 1.0
    norm = TwoSlopeNorm(vmin=-vmax, vcenter=0.0, vmax=vmax)
    fig, ax = plt.subplots(figsize=(7, 6))
    sc = ax.scatter([p[1] for p in rate], [p[0] for p in rate], c=[v / d for v in rate.values()], cmap="RdBu_r", norm=norm,
                    s=260, marker="s", edgecolors="k")
    skipped = [r for r in rows if r["status"] == "stroke_too_wide"]
    if skipped:
        ax.scatter([r["frequency"] for r in skipped], [r["amplitude"] for r in skipped], marker="x", c="0.5",
                   label="stroke wider than the box")
    pending = [r for r in rows if r["status"] == "pending"]
    if pending:  # phase_diagram --collect of a sweep in progress
        ax.scatter([r["frequency"] for r in pending], [r["amplitude"] for r in pending], marker="o", s=12, c="0.6",
                   label=f"not run yet ({len(pending)})")
    fig.colorbar(sc, ax=ax, label="initial rise rate [d/s] (mean over seeds)")
    f_lo, f_hi = 0.8 * min(r["frequency"] for r in rows), 1.1 * max(r["frequency"] for r in rows)
    a_lo, a_hi = 0.0, 1.1 * max(r["amplitude"] for r in rows)
    ax.axvline(f_c, color="k", ls="-", lw=1, label=f"f_c = {f_c:.2f} Hz")
    ax.axhline(a_min, color="k", ls=":", lw=1, label=f"A_min = {a_min:.2f} m/s")
    ff = [f_lo + (f_hi - f_lo) * k / 200 for k in range(201)]
    ax.plot(ff, [args.g_c / (2 * math.pi * x) for x in ff], "k--", lw=1, label=f"A omega = {args.g_c:g} m/s² (paper)")
    if g_c_sweep:
        ax.plot(ff, [g_c_sweep / (2 * math.pi * x) for x in ff], "m--", lw=1,
                label=f"A omega = {g_c_sweep:.0f} ± {g_c_err:.0f} m/s² (this sweep)")
    per_a = [r for r in theory.get("g_c_by_amplitude", []) if r.get("g_c") is not None]
    if per_a:  # the sinking boundary of each amplitude on its own: constant A omega if the model holds
        ax.errorbar([r["g_c"] / (2 * math.pi * r["A"]) for r in per_a], [r["A"] for r in per_a],
                    xerr=[r["uncertainty"] / (2 * math.pi * r["A"]) for r in per_a], fmt="D", color="m", ms=5,
                    capsize=3, label="sinking boundary at each A (this sweep)")
    rise_a = [r for r in theory.get("rise_frequency_by_amplitude", []) if r.get("f_rise") is not None]
    if rise_a:  # where each amplitude stops rising: f_c for every A if the model holds
        ax.errorbar([r["f_rise"] for r in rise_a], [r["A"] + 0.06 for r in rise_a], xerr=[r["uncertainty"] for r in rise_a],
                    fmt="^", color="g", ms=5, capsize=3, label="rising stops at each A (this sweep)")
    ax.set_xlim(f_lo, f_hi)
    ax.set_ylim(a_lo, a_hi)
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("A [m/s]")
    ax.set_title("Initial rise rate (t ≤ window)" + suffix, fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)  # below: no marker hidden
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "phase_diagram.png"), 120)

    # 2. Rise rate against A omega.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cmap = plt.get_cmap("viridis")
    for k, a in enumerate(As):
        pts = sorted((r["A_omega"], r["initial_rise_rate"] / d) for r in good if r["amplitude"] == a)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=cmap(k / max(1, len(As) - 1)), label=f"A = {a:g} m/s")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.axvline(args.g_c, color="k", ls="--", lw=1, label=f"g_c = {args.g_c:g} m/s² (paper)")
    if g_c_sweep:
        ax.axvspan(g_c_sweep - g_c_err, g_c_sweep + g_c_err, color="m", alpha=0.15,
                   label=f"g_c = {g_c_sweep:.0f} ± {g_c_err:.0f} m/s² (this sweep)")
    ax.set_xscale("log")
    ax.set_xlabel("A omega [m/s²]")
    ax.set_ylabel("initial rise rate [d/s]")
    ax.set_title("Initial rise rate vs A omega" + suffix, fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "rate_vs_a_omega.png"), 120)

    # 3. Rise curves for A = 2 and A = 4 (seed 0).
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, a in zip(axes, (2.0, 4.0)):
        sel = sorted((r for r in good if r["amplitude"] == a and r["seed"] == 0), key=lambda r: r["frequency"])
        for k, r in enumerate(sel):
            path = os.path.join(args.sweep, "runs", r["run"], args.trajectory)
            if not os.path.exists(path):
                continue
            t, rise = read_trajectory(path)
            ax.plot(t, [y / d for y in rise], color=plt.get_cmap("plasma")(k / max(1, len(sel) - 1)),
                    label=f"f = {r['frequency']:g} Hz")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_title(f"A = {a:g} m/s" + ("" if sel else " (no finished runs)") + suffix, fontsize=10)
        ax.set_xlabel("t [s]")
        if sel:
            ax.legend(fontsize=7)
    axes[0].set_ylabel("rise ΔY [d]")
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "rise_curves.png"), 120)

    # 4. Settling (final) depth against A and against f.
    depth = mean_by_point(rows, "final_depth")
    statuses = collections.defaultdict(set)  # (A, f) -> the statuses of its valid seeds
    for r in rows:
        if r["status"] not in BAD:
            statuses[(r["amplitude"], r["frequency"])].add(r["status"])
    # "surface": a seed reached it; "settled": every seed settled; "moving": the rest.
    state = {p: "surface" if "reached_surface" in st else "settled" if st == {"settled"} else "moving"
             for p, st in statuses.items()}
    marker = {"settled": ("o", True), "moving": ("o", False), "surface": ("^", False)}

    def depth_line(ax, points, color, label):
        """points: [(A or f, depth [d], state)], sorted."""
        ax.plot([x for x, _, _ in points], [y for _, y, _ in points], "-", color=color, label=label)
        for x, y, st in points:
            shape, filled = marker[st]
            ax.plot(x, y, shape, color=color, markerfacecolor=color if filled else "white")

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for k, f in enumerate(fs):
        depth_line(axes[0], sorted((p[0], v / d, state[p]) for p, v in depth.items() if p[1] == f),
                   cmap(k / max(1, len(fs) - 1)), f"f = {f:g} Hz")
    for k, a in enumerate(As):
        depth_line(axes[1], sorted((p[1], v / d, state[p]) for p, v in depth.items() if p[0] == a),
                   cmap(k / max(1, len(As) - 1)), f"A = {a:g} m/s")
    h0 = sum(r["initial_depth"] for r in good) / len(good) / d
    for ax in axes:
        ax.axhline(h0, color="0.5", ls=":", lw=1, label=f"initial depth {h0:.1f} d")
    for st, text in (("settled", "settled"), ("moving", "still moving"), ("surface", "reached the surface")):
        shape, filled = marker[st]
        axes[1].plot([], [], shape, color="0.3", markerfacecolor="0.3" if filled else "white", label=text)
    for ax in axes:
        ax.legend(fontsize=7)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("A [m/s]")
    axes[1].set_xlabel("f [Hz]")
    axes[0].set_ylabel("initial depth - final rise [d]")
    axes[0].set_title("Final depth against A" + suffix, fontsize=10)
    axes[1].set_title("Final depth against f" + suffix, fontsize=10)
    fig.tight_layout()
    talus_figures.save_atomically(fig, os.path.join(out, "settling_depth.png"), 120)
    print("plot_phase_diagram: wrote", ", ".join(os.path.join(out, n) for n in
          ("phase_diagram.png", "rate_vs_a_omega.png", "rise_curves.png", "settling_depth.png")))


if __name__ == "__main__":
    main()
