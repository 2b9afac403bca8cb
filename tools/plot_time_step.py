#!/usr/bin/python3
"""Time-step study: rise curves of the same (A, f) runs from sweeps at different dt.

usage: /usr/bin/python3 tools/plot_time_step.py --out FIG.png [--csv TABLE.csv] [--t-max T] DT=SWEEP_DIR ...

Each SWEEP_DIR is a phase_diagram output made with --dt DT; runs present in every directory are
overlaid (one panel per (A, f), seed 0) and compared at the common times: the table gives each dt's
rise at t_max and its largest deviation from the smallest dt's curve (in d).
"""
import argparse
import csv
import io
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)


def trajectory(path):
    t, y = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            t.append(float(r["t"]))
            y.append(float(r["rise"]))
    return t, y


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+", help="DT=SWEEP_DIR")
    ap.add_argument("--out", required=True)
    ap.add_argument("--csv", default=None)
    ap.add_argument("--t-max", type=float, default=None, help="compare up to this time [s] (default: the shortest run)")
    ap.add_argument("--d", type=float, default=0.01)
    args = ap.parse_args()
    sweeps = []
    for s in args.sweeps:
        dt, path = s.split("=", 1)
        sweeps.append((float(dt), path))
    sweeps.sort()
    runs = None
    for _, path in sweeps:
        names = {n for n in os.listdir(os.path.join(path, "runs")) if n.endswith("_s0")
                 and os.path.exists(os.path.join(path, "runs", n, "trajectory.csv"))}
        runs = names if runs is None else runs & names
    runs = sorted(runs or [])
    if not runs:
        raise SystemExit("plot_time_step: no run common to every sweep")
    fig, axes = plt.subplots(1, len(runs), figsize=(5 * len(runs), 4), squeeze=False)
    rows = []
    for ax, name in zip(axes[0], runs):
        curves = [(dt, trajectory(os.path.join(p, "runs", name, "trajectory.csv"))) for dt, p in sweeps]
        t_max = args.t_max or min(c[1][0][-1] for c in curves)
        ref_dt, (ref_t, ref_y) = curves[0]
        ref = {round(t, 9): y for t, y in zip(ref_t, ref_y)}
        for dt, (t, y) in curves:
            keep = [(a, b) for a, b in zip(t, y) if a <= t_max + 1e-12]
            ax.plot([a for a, _ in keep], [b / args.d for _, b in keep], label=f"dt = {dt:g} s")
            dev = max((abs(b - ref[round(a, 9)]) for a, b in keep if round(a, 9) in ref), default=float("nan"))
            rows.append({"run": name, "dt": dt, "rise_at_t_max_d": keep[-1][1] / args.d, "t_max": keep[-1][0],
                         "max_deviation_from_smallest_dt_d": dev / args.d})
        ax.set_title(name.replace("_s0", "").replace("_", ", ").replace("A", "A = ").replace("f", "f = "), fontsize=10)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("rise [d]")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.legend(fontsize=8)
    fig.suptitle("Time-step study (Gear 6-value, the paper's contact law)", fontsize=10)
    fig.tight_layout()
    talus_figures.save_atomically(fig, args.out, 120)
    if args.csv:
        table = io.StringIO()
        w = csv.DictWriter(table, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
        talus_figures.write_text_atomically(args.csv, table.getvalue())
    for r in rows:
        print(f"{r['run']:>16} dt = {r['dt']:<8g} rise(t = {r['t_max']:g} s) = {r['rise_at_t_max_d']:+.4f} d, "
              f"max |rise - rise(dt = {sweeps[0][0]:g})| = {r['max_deviation_from_smallest_dt_d']:.4f} d")


if __name__ == "__main__":
    main()
