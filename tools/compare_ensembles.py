#!/usr/bin/python3
"""Two ensembles of the same (A, f) points compared: e.g. Gear at 5e-7 s against
verlet-implicit at 1e-5 s, each a phase_diagram output directory run with --seeds K.

usage: /usr/bin/python3 tools/compare_ensembles.py --out FIG.png [--table TABLE.csv] [--title T]
           LABEL_A=DIR_A LABEL_B=DIR_B

For every (A, f) that both directories hold (runs/<run>/summary.json with status other than
failed, and trajectory.csv or trajectory.csv.gz), per ensemble: the number of seeds n, the mean initial rise rate and its
standard error s / sqrt(n) (in d/s), then the difference B - A, the combined standard error
sqrt(se_A^2 + se_B^2) and z = difference / combined error (|z| < 2: the means agree within two
combined standard errors). The rise curves (in d) are averaged seed by seed on A's sample times;
`bands_overlap` is the fraction of those times at which the two mean curves lie within each
other's error bands (|mean_B - mean_A| <= se_A + se_B). The figure draws each point's two mean
curves with their bands (mean +- one standard error); figure and table are written atomically.
"""
import argparse
import csv
import glob
import gzip
import io
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)


def fail(message):
    sys.exit(f"compare_ensembles: {message}")


def load(directory, d):
    """{(A, f): [(rate [d/s], times [s], rise [d]), ...]} of a phase_diagram directory."""
    if not os.path.isdir(os.path.join(directory, "runs")):
        fail(f"'{directory}' is not a phase_diagram output directory (no runs/)")
    points = {}
    for summary in sorted(glob.glob(os.path.join(directory, "runs", "*", "summary.json"))):
        with open(summary) as f:
            j = json.load(f)
        if not talus_figures.usable_run(j):
            continue
        times, rise = [], []
        trajectory = os.path.join(os.path.dirname(summary), "trajectory.csv")
        opener = open
        if not os.path.exists(trajectory) and os.path.exists(trajectory + ".gz"):
            trajectory, opener = trajectory + ".gz", gzip.open  # as committed under docs/
        with opener(trajectory, "rt") as f:
            for row in csv.DictReader(f):
                times.append(float(row["t"]))
                rise.append(float(row["rise"]) / d)
        points.setdefault((j["amplitude"], j["frequency"]), []).append((j["initial_rise_rate"] / d, times, rise))
    return points


mean_and_error = talus_figures.mean_se


def interpolate(times, values, t):
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    lo, hi = 0, len(times) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if times[mid] <= t:
            lo = mid
        else:
            hi = mid
    w = (t - times[lo]) / (times[hi] - times[lo])
    return values[lo] + w * (values[hi] - values[lo])


def curve_band(runs, grid):
    means, errors = [], []
    for t in grid:
        m, e = mean_and_error([interpolate(times, rise, t) for _, times, rise in runs])
        means.append(m)
        errors.append(e)
    return means, errors


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ensembles", nargs=2, help="LABEL=DIR (twice)")
    ap.add_argument("--out", required=True, help="the figure (PNG)")
    ap.add_argument("--table", help="also write the table as CSV")
    ap.add_argument("--title", default="")
    ap.add_argument("--d", type=float, default=0.01, help="length unit [m] (default 1 cm)")
    args = ap.parse_args()
    labels, data = [], []
    for spec in args.ensembles:
        if "=" not in spec:
            fail(f"'{spec}': expected LABEL=DIR")
        label, directory = spec.split("=", 1)
        labels.append(label)
        data.append(load(directory, args.d))
    common = sorted(set(data[0]) & set(data[1]))
    if not common:
        fail("the two directories hold no (A, f) point in common")

    columns = ["amplitude", "frequency", "n_a", "rate_a", "se_a", "n_b", "rate_b", "se_b", "difference",
               "combined_se", "z", "within_two_se", "bands_overlap"]
    rows = []
    fig, axes = plt.subplots(1, len(common), figsize=(4.6 * len(common), 4.0), squeeze=False)
    for ax, key in zip(axes[0], common):
        a_runs, b_runs = data[0][key], data[1][key]
        ma, sa = mean_and_error([r for r, _, _ in a_runs])
        mb, sb = mean_and_error([r for r, _, _ in b_runs])
        combined = math.hypot(sa, sb)
        z = (mb - ma) / combined if combined > 0 else float("nan")
        end = min(min(t[-1] for _, t, _ in a_runs), min(t[-1] for _, t, _ in b_runs))
        grid = [t for t in a_runs[0][1] if t <= end]
        ca, ea = curve_band(a_runs, grid)
        cb, eb = curve_band(b_runs, grid)
        overlap = sum(1 for k in range(len(grid)) if abs(cb[k] - ca[k]) <= ea[k] + eb[k]) / len(grid)
        rows.append([key[0], key[1], len(a_runs), ma, sa, len(b_runs), mb, sb, mb - ma, combined, z,
                     int(abs(z) < 2), overlap])
        for (c, e, label, colour) in ((ca, ea, labels[0], "tab:blue"), (cb, eb, labels[1], "tab:orange")):
            n = len(a_runs) if label == labels[0] else len(b_runs)
            ax.plot(grid, c, color=colour, lw=1.2, label=f"{label} (n = {n})")
            ax.fill_between(grid, [m - s for m, s in zip(c, e)], [m + s for m, s in zip(c, e)], color=colour, alpha=0.25, lw=0)
        ax.set_title(f"A = {key[0]:g} m/s, f = {key[1]:g} Hz\nrate {ma:+.2f} ± {sa:.2f} vs {mb:+.2f} ± {sb:.2f} d/s (z = {z:+.2f})",
                     fontsize=9)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("rise [d]  (mean ± 1 s.e.)")
        ax.axhline(0, color="grey", lw=0.5)
        ax.legend(fontsize=8)
    if args.title:  # wrapped to the figure's width (one panel is narrow)
        fig.suptitle(textwrap.fill(args.title, width=55 * len(common)), fontsize=9)
    fig.tight_layout()
    talus_figures.save_atomically(fig, args.out, 130)

    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([f"{v:.6g}" if isinstance(v, float) else v for v in r])
    if args.table:
        talus_figures.write_text_atomically(args.table, text.getvalue())
    sys.stdout.write(text.getvalue())


if __name__ == "__main__":
    main()
