#!/usr/bin/python3
"""The controlled changes of docs/reproduction.md as a figure.

usage: /usr/bin/python3 tools/plot_controls.py --out FIG.png

For each change of tools/report.py's CHANGES that has runs under docs/figures/science/, the mean
initial rise rate at A = 2 m/s, 12 and 20 Hz, with one standard error, beside the reference; the
paper's boundary would put both points below zero. Written atomically.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402  (tools/, next to this script)
import talus_figures  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="figure (PNG)")
    a = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    changes = [(label, directory) for label, directory, _ in report.CHANGES if report.has_runs(directory)]
    if not changes:
        sys.exit("plot_controls.py: no runs of the controlled changes under docs/figures/science/")
    fig, ax = plt.subplots(figsize=(8, 0.55 * len(changes) + 1.6))
    for n, (label, directory) in enumerate(changes):
        for (A, f), colour, shift in zip(report.CONTROL_POINTS, ("tab:blue", "tab:red"), (-0.12, 0.12)):
            m, se = report.mean_se(report.one(directory, A, f))
            ax.errorbar([m], [n + shift], xerr=[se], fmt="o", color=colour, capsize=3,
                        label="%g Hz" % f if n == 0 else None)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(range(len(changes)))
    ax.set_yticklabels([label for label, _ in changes], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("initial rise rate [d/s] (mean ± s.e.), A = 2 m/s, 6,000 discs, 0.5 s")
    ax.set_title("controlled changes at the boundary")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    talus_figures.save_atomically(fig, a.out, 130)


if __name__ == "__main__":
    main()
