#!/usr/bin/python3
"""The cavity model's bounds measured at each amplitude on its own, against A, for one or more
sweeps (docs/figures/science/bounds/README.md).

usage: /usr/bin/python3 tools/plot_bounds_by_amplitude.py --out FIG.png [--g-c 120] [--f-c 9.04] LABEL=SWEEP/theory.json ...

Reads g_c_by_amplitude and rise_frequency_by_amplitude from each theory.json (written by
phase_diagram, or by --collect for a sweep in progress) and draws, left, the sinking boundary
g_c(A) beside the paper's single g_c and, right, the frequency above which each amplitude stops
rising beside the model's f_c. Amplitudes without a boundary in their runs are listed in the
legend, not drawn.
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
    ap.add_argument("--f-c", type=float, default=None, help="the model's f_c [Hz] (default: theory.json's f_c)")
    ap.add_argument("--title", default="")
    args = ap.parse_args()

    series = []
    for item in args.sweeps:
        label, sep, path = item.rpartition("=")  # the label may hold "="
        if not sep or not label or not path:
            sys.exit(f"plot_bounds_by_amplitude: '{item}': expected LABEL=THEORY_JSON")
        try:
            with open(path) as f:
                theory = json.load(f)
        except (OSError, ValueError) as e:
            sys.exit(f"plot_bounds_by_amplitude: {path}: {e}")
        for key in ("g_c_by_amplitude", "rise_frequency_by_amplitude"):
            if key not in theory:
                sys.exit(f"plot_bounds_by_amplitude: {path}: no {key} (a theory.json written before phase_diagram recorded the bounds at each amplitude?)")
        series.append((label, theory))
    f_c = args.f_c if args.f_c is not None else series[0][1].get("f_c", 9.04)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_g, ax_f) = plt.subplots(1, 2, figsize=(12, 4.8))
    ax_g.axhspan(args.g_c - args.g_c_error, args.g_c + args.g_c_error, color="k", alpha=0.15)
    ax_g.axhline(args.g_c, color="k", ls="--", lw=1, label=f"paper: g_c = {args.g_c:g} ± {args.g_c_error:g} m/s², every A")
    ax_f.axhline(f_c, color="k", ls="-", lw=1, label=f"cavity model: f_c = {f_c:.2f} Hz, every A")
    markers = "osD^v"
    all_a = []

    def draw(ax, k, label, rows, key):
        done = [r for r in rows if r.get(key) is not None]
        none = [r["A"] for r in rows if r.get(key) is None]
        text = label + ("" if not none else "; no boundary at A = " + ", ".join(f"{a:g}" for a in none))
        # Offset the series a little in A so that their error bars do not hide each other.
        shift = 0.04 * (k - (len(series) - 1) / 2)
        ax.errorbar([r["A"] + shift for r in done], [r[key] for r in done], yerr=[r["uncertainty"] for r in done],
                    fmt=markers[k % len(markers)] + "-", ms=6, capsize=3, label=text)

    for k, (label, theory) in enumerate(series):
        all_a += [r["A"] for r in theory["g_c_by_amplitude"]]
        draw(ax_g, k, label, theory["g_c_by_amplitude"], "g_c")
        draw(ax_f, k, label, theory["rise_frequency_by_amplitude"], "f_rise")
    suffix = (" — " + args.title) if args.title else ""
    for ax in (ax_g, ax_f):
        ax.set_xlim(0.0, 1.1 * max(all_a) if all_a else 5.0)
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel("A [m/s]")
        ax.legend(fontsize=7, loc="upper left")
    ax_g.set_ylabel("sinking boundary A omega at this A [m/s²]")
    ax_g.set_title("Sinking sets in above (g_c at each A)" + suffix, fontsize=10)
    ax_f.set_ylabel("rising stops above f [Hz]")
    ax_f.set_title("Rising stops above (f_c at each A)" + suffix, fontsize=10)
    fig.tight_layout()
    talus_figures.save_atomically(fig, args.out, 120)
    print("plot_bounds_by_amplitude: wrote " + args.out)


if __name__ == "__main__":
    main()
