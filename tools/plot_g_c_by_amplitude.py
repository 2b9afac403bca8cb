#!/usr/bin/python3
"""The sinking boundary of each amplitude on its own, against A, for one or more sweeps
(docs/reproduction.md, "Is the sinking boundary one A omega?").

usage: /usr/bin/python3 tools/plot_g_c_by_amplitude.py --out FIG.png [--g-c 120] LABEL=SWEEP/theory.json ...

Reads g_c_by_amplitude from each theory.json (written by phase_diagram, or by --collect for a sweep
in progress) and draws g_c(A) with its uncertainty beside the paper's single g_c. Amplitudes
without a boundary in their runs are listed in the legend, not drawn.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import talus_figures  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweeps", nargs="+", metavar="LABEL=THEORY_JSON")
    ap.add_argument("--out", required=True, help="the PNG to write")
    ap.add_argument("--g-c", type=float, default=120.0, help="the paper's g_c [m/s^2] (default 120)")
    ap.add_argument("--g-c-error", type=float, default=5.0, help="its uncertainty (default 5)")
    ap.add_argument("--title", default="")
    args = ap.parse_args()

    series = []
    for item in args.sweeps:
        label, sep, path = item.rpartition("=")  # the label may hold "="
        if not sep or not label or not path:
            sys.exit(f"plot_g_c_by_amplitude: '{item}': expected LABEL=THEORY_JSON")
        try:
            with open(path) as f:
                rows = json.load(f).get("g_c_by_amplitude")
        except (OSError, ValueError) as e:
            sys.exit(f"plot_g_c_by_amplitude: {path}: {e}")
        if rows is None:
            sys.exit(f"plot_g_c_by_amplitude: {path}: no g_c_by_amplitude (a theory.json from before session 7?)")
        series.append((label, rows))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.axhspan(args.g_c - args.g_c_error, args.g_c + args.g_c_error, color="k", alpha=0.15)
    ax.axhline(args.g_c, color="k", ls="--", lw=1, label=f"paper: g_c = {args.g_c:g} ± {args.g_c_error:g} m/s², every A")
    markers = "osD^v"
    all_a = []
    for k, (label, rows) in enumerate(series):
        done = [r for r in rows if r.get("g_c") is not None]
        none = [r["A"] for r in rows if r.get("g_c") is None]
        all_a += [r["A"] for r in rows]
        text = label + ("" if not none else "; no boundary at A = " + ", ".join(f"{a:g}" for a in none))
        # Offset the series a little in A so that their error bars do not hide each other.
        shift = 0.04 * (k - (len(series) - 1) / 2)
        ax.errorbar([r["A"] + shift for r in done], [r["g_c"] for r in done], yerr=[r["uncertainty"] for r in done],
                    fmt=markers[k % len(markers)] + "-", ms=6, capsize=3, label=text)
    ax.set_xlim(0.0, 1.1 * max(all_a) if all_a else 5.0)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("A [m/s]")
    ax.set_ylabel("sinking boundary A omega at this A [m/s²]")
    ax.set_title("The sinking boundary at each amplitude" + ((" — " + args.title) if args.title else ""), fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    talus_figures.save_atomically(fig, args.out, 120)
    print("plot_g_c_by_amplitude: wrote " + args.out)


if __name__ == "__main__":
    main()
