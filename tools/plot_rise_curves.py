#!/usr/bin/python3
"""Rise curves of several runs on one plot (e.g. a parameter scan such as the Young's-modulus test).

usage: /usr/bin/python3 tools/plot_rise_curves.py --out FIG.png [--title T] [--against t|path] LABEL=TRAJECTORY.csv ...

Each TRAJECTORY.csv is a run's trajectory (phase_diagram's runs/<run>/trajectory.csv or the
intruder program's trajectory.csv); the rise y - y(0) is drawn in units of --d (default 1 cm).
--against path draws it against the horizontal path length the intruder has travelled,
sum |x(t_k+1) - x(t_k)| in units of --d, instead of against t: an oscillating run and a one-way
drag then compare by the rise per distance dragged. The picture is written atomically.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus_figures  # noqa: E402 (tools/, next to this script)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=TRAJECTORY.csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--d", type=float, default=0.01, help="length unit of the rise (and path) axis [m]")
    ap.add_argument("--against", choices=("t", "path"), default="t",
                    help="horizontal axis: time, or the horizontal path length travelled (default t)")
    args = ap.parse_args()
    many = len(args.runs) > 8  # then the legend goes beside the plot and 20 colours x 3 line styles
    fig, ax = plt.subplots(figsize=(10.5, 5.2) if many else (6.4, 4.2))
    for k, spec in enumerate(args.runs):
        if "=" not in spec:
            sys.exit(f"plot_rise_curves: '{spec}': expected LABEL=TRAJECTORY.csv")
        label, path = spec.rsplit("=", 1)
        along, rise = [], []  # the horizontal axis: t or x (the path travelled, below)
        try:
            with open(path, newline="") as f:
                for r in csv.DictReader(f):
                    along.append(float(r["x"] if args.against == "path" else r["t"]))
                    rise.append(float(r["rise"]) / args.d)
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"plot_rise_curves: {path}: {'missing column ' if isinstance(e, KeyError) else ''}{e}")
        if args.against == "path":
            along = talus_figures.path_travelled(along, args.d)
        style = {"color": plt.cm.tab20(k % 20), "ls": ("-", "--", ":")[k // 20 % 3]} if many else {}
        ax.plot(along, rise, label=label, **style)
    ax.set_xlabel("t [s]" if args.against == "t" else f"horizontal path travelled [{args.d:g} m]")
    ax.set_ylabel(f"rise [{args.d:g} m]")
    ax.grid(alpha=0.3)
    if many:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=1 + len(args.runs) // 26, frameon=False)
    else:
        ax.legend(fontsize=8)
    if args.title:
        ax.set_title(args.title, fontsize=10)
    fig.tight_layout()
    talus_figures.save_atomically(fig, args.out, 110)


if __name__ == "__main__":
    main()
