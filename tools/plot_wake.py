#!/usr/bin/python3
"""The wake of the intruder in several runs of the `wake` program, side by side (claim iii).

usage: /usr/bin/python3 tools/plot_wake.py --out FIG.png LABEL=WAKE_DIR ...

Three panels against t / T (T = 1/f): the empty fraction of the wake region (dashed: at rest),
the rms speed of the discs under the intruder (the cavity base), and the rise in d.
The picture is written atomically (a temporary file renamed into place).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)
from wake_table import load  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=WAKE_DIR")
    ap.add_argument("--out", required=True)
    ap.add_argument("--d", type=float, default=0.01, help="mean bed-disc diameter [m]")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    rows = (len(args.runs) + 2) // 3  # legend rows, below the panels (it hid the curves inside)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8 + 0.22 * rows))
    for k, spec in enumerate(args.runs):
        if "=" not in spec:
            ap.error(f"expected LABEL=WAKE_DIR, got '{spec}'")
        label, path = spec.split("=", 1)
        summary, c = load(path)
        period = 1.0 / summary["frequency"]
        phase = [t / period for t in c["t"]]
        colour = f"C{k}"
        text = f"{label} (A = {summary['amplitude']:g} m/s, f = {summary['frequency']:g} Hz, A\u03c9 = {summary['A_omega']:.0f})"
        axes[0].plot(phase, c["void_fraction"], color=colour, label=text)
        axes[0].axhline(summary["void_fraction_at_rest"], color=colour, ls="--", lw=0.8)
        axes[1].plot(phase, c["base_speed"], color=colour)
        axes[2].plot(phase, [r / args.d for r in c["rise"]], color=colour)
    axes[0].set_ylabel("empty fraction of the wake region")
    axes[1].set_ylabel("rms speed of the cavity base [m/s]")
    axes[2].set_ylabel("rise [d]")
    for a in axes:
        a.set_xlabel("t / T")
        a.grid(alpha=0.3)
    axes[0].set_ylim(0, 1)
    fig.legend(*axes[0].get_legend_handles_labels(), fontsize=8, loc="lower center", ncol=3, frameon=False)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout(rect=(0, 0.22 * rows / (3.8 + 0.22 * rows) + 0.02, 1, 1))
    talus_figures.save_atomically(fig, args.out, 110)


if __name__ == "__main__":
    main()
