#!/usr/bin/python3
"""The rise/sink boundary of a phase_diagram ensemble, with statistical errors.

usage: /usr/bin/python3 tools/boundary.py --table TABLE.csv [--crossings CROSSINGS.csv]
           [--out FIG.png] [--bootstrap N] [--title T] DIR [DIR ...]

Reads every DIR/runs/<run>/summary.json (status other than failed or stroke_too_wide) of one or
more phase_diagram output directories run with --seeds K. Per (A, f): the number of seeds n, the
mean initial rise rate and its standard error s / sqrt(n), in d/s (d = 0.01 m). Per amplitude:
the frequency f0 where the mean rate crosses zero, from a straight line fitted (weighted by
1 / se^2) to the frequencies around the change of sign (the last two before it and the first two
after it, as far as they exist), and its standard error from a bootstrap over the seeds (each
resample draws every (A, f)'s seeds with replacement; the seed is fixed, so the numbers are
reproducible). With it: A omega0 = 2 pi f0 A and A omega0^2 at the crossing. Which of f0,
A omega0 and A omega0^2 is constant along the boundary: each one's weighted mean over the
amplitudes, chi^2 against that constant, its degrees of freedom and p-value (p < 0.05: not
constant). An amplitude without a change of sign gets no crossing (said in the table).
Outputs are written atomically; the figure shows the means with their errors and the fits.
"""
import argparse
import csv
import glob
import io
import json
import math
import os
import random
import sys

import talus_figures  # tools/, next to this script

D = 0.01  # bed disc diameter [m]


def read_runs(dirs):
    rates = {}  # (A, f) -> [rate in d/s]
    for d in dirs:
        files = sorted(glob.glob(os.path.join(d, "runs", "*", "summary.json")))
        if not files:
            sys.exit("boundary.py: %s: no runs/*/summary.json (not a phase_diagram output directory?)" % d)
        for path in files:
            with open(path) as f:
                j = json.load(f)
            if not talus_figures.usable_run(j):
                continue
            rates.setdefault((float(j["amplitude"]), float(j["frequency"])), []).append(float(j["initial_rise_rate"]) / D)
    return rates


mean_se = talus_figures.mean_se


def fit_crossing(points):
    """points: [(f, mean, se)] sorted by f. The zero of the weighted line through the frequencies
    around the first change of sign of the mean, or None."""
    for k in range(len(points) - 1):
        if points[k][1] > 0.0 >= points[k + 1][1]:
            window = points[max(0, k - 1):k + 3]
            break
    else:
        return None
    ses = [p[2] for p in window if p[2] > 0.0 and math.isfinite(p[2])]
    floor = min(ses) if ses else 1.0
    w = [1.0 / max(p[2] if math.isfinite(p[2]) else floor, floor) ** 2 for p in window]
    sw = sum(w)
    fm = sum(wi * p[0] for wi, p in zip(w, window)) / sw
    rm = sum(wi * p[1] for wi, p in zip(w, window)) / sw
    sff = sum(wi * (p[0] - fm) ** 2 for wi, p in zip(w, window))
    if sff == 0.0:
        return None
    slope = sum(wi * (p[0] - fm) * (p[1] - rm) for wi, p in zip(w, window)) / sff
    if slope >= 0.0:
        return None
    return fm - rm / slope, slope, fm, rm, (window[0][0], window[-1][0])


def chi2_survival(x, dof):
    """P(chi^2_dof > x): the regularized upper incomplete gamma Q(dof/2, x/2)."""
    a, z = dof / 2.0, x / 2.0
    if z <= 0.0:
        return 1.0
    if z < a + 1.0:  # series for P, then 1 - P
        term = total = 1.0 / a
        k = a
        while abs(term) > 1e-15 * abs(total):
            k += 1.0
            term *= z / k
            total += term
        return max(0.0, 1.0 - total * math.exp(-z + a * math.log(z) - math.lgamma(a)))
    # continued fraction for Q (Lentz)
    tiny = 1e-300
    b = z + 1.0 - a
    c, d = 1.0 / tiny, 1.0 / b
    h = d
    for i in range(1, 500):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return math.exp(-z + a * math.log(z) - math.lgamma(a)) * h


def point_statistics(rates):
    """(A, f) -> (n, mean, se) of the rates."""
    stats = {}
    for key in sorted(rates):
        m, se = mean_se(rates[key])
        stats[key] = (len(rates[key]), m, se)
    return stats


def bootstrap_crossings(rates, stats, bootstrap):
    """A -> (f0, se of f0, fraction of resamples without a crossing, the fit) or None: the zero
    crossing of each amplitude's mean rates and its bootstrap error over the seeds (fixed seed)."""
    amplitudes = sorted({A for A, _ in rates})
    rng = random.Random(20261221)
    crossings = {}
    for A in amplitudes:
        freqs = sorted(f for B, f in rates if B == A)
        points = [(f, stats[(A, f)][1], stats[(A, f)][2]) for f in freqs]
        best = fit_crossing(points)
        if best is None:
            crossings[A] = None
            continue
        samples, lost = [], 0
        for _ in range(bootstrap):
            resampled = []
            for f in freqs:
                v = rates[(A, f)]
                r = [v[rng.randrange(len(v))] for _ in v]
                m, se = mean_se(r)
                resampled.append((f, m, stats[(A, f)][2]))  # the fit's weights stay those of the data
            fit = fit_crossing(resampled)
            if fit is None:
                lost += 1
            else:
                samples.append(fit[0])
        mean_f = sum(samples) / len(samples) if samples else float("nan")
        se_f = math.sqrt(sum((s - mean_f) ** 2 for s in samples) / (len(samples) - 1)) if len(samples) > 1 else float("nan")
        crossings[A] = (best[0], se_f, lost / bootstrap, best)

    return crossings


def crossing_tables(amplitudes, stats, crossings):
    """The rows of crossings.csv: per amplitude, then the constancy test of each candidate."""
    rows = [["amplitude", "f0_hz", "se_f0_hz", "A_omega0", "se_A_omega0", "A_omega0_sq", "se_A_omega0_sq", "bootstrap_without_crossing",
             "seeds_per_point"]]
    quantities = {"f0": [], "A_omega0": [], "A_omega0_sq": []}
    for A in amplitudes:
        c = crossings[A]
        seeds = sorted({stats[(A, f)][0] for B, f in stats if B == A})
        if c is None:
            rows.append([A, "no change of sign", "", "", "", "", "", "", "/".join(map(str, seeds))])
            continue
        f0, se, lost, _ = c
        w0 = 2.0 * math.pi * f0
        values = {"f0": (f0, se), "A_omega0": (A * w0, A * 2.0 * math.pi * se), "A_omega0_sq": (A * w0 * w0, 2.0 * A * w0 * 2.0 * math.pi * se)}
        for k, v in values.items():
            quantities[k].append(v)
        rows.append([A, "%.4g" % f0, "%.2g" % se, "%.4g" % values["A_omega0"][0], "%.2g" % values["A_omega0"][1],
                     "%.4g" % values["A_omega0_sq"][0], "%.2g" % values["A_omega0_sq"][1], "%.3f" % lost, "/".join(map(str, seeds))])
    tests = [["quantity", "weighted_mean", "se", "chi2", "dof", "p_value"]]
    for k, vs in quantities.items():
        vs = [(v, s) for v, s in vs if math.isfinite(s) and s > 0.0]
        if len(vs) < 2:
            continue
        wsum = sum(1.0 / s ** 2 for _, s in vs)
        mean = sum(v / s ** 2 for v, s in vs) / wsum
        chi2 = sum(((v - mean) / s) ** 2 for v, s in vs)
        dof = len(vs) - 1
        tests.append([k, "%.4g" % mean, "%.2g" % (1.0 / math.sqrt(wsum)), "%.3g" % chi2, dof, "%.3g" % chi2_survival(chi2, dof)])
    return rows, tests


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--table", required=True, help="per (A, f): n, mean, se [d/s]")
    ap.add_argument("--crossings", help="per amplitude: f0, A omega0, A omega0^2 with errors; then the constancy tests")
    ap.add_argument("--out", help="figure (PNG)")
    ap.add_argument("--bootstrap", type=int, default=2000)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    if a.bootstrap < 100:
        sys.exit("boundary.py: --bootstrap: at least 100 resamples, got %d" % a.bootstrap)
    rates = read_runs(a.dirs)
    amplitudes = sorted({A for A, _ in rates})

    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["amplitude", "frequency", "seeds", "mean_rate_d_per_s", "se_d_per_s"])
    stats = point_statistics(rates)
    for (A, f), (n, m, se) in sorted(stats.items()):
        w.writerow([A, f, n, "%.6g" % m, "%.3g" % se])
    talus_figures.write_text_atomically(a.table, out.getvalue())

    crossings = bootstrap_crossings(rates, stats, a.bootstrap)

    rows, tests = crossing_tables(amplitudes, stats, crossings)
    text = io.StringIO()
    cw = csv.writer(text, lineterminator="\n")
    cw.writerows(rows)
    text.write("\n")
    cw.writerows(tests)
    if a.crossings:
        talus_figures.write_text_atomically(a.crossings, text.getvalue())
    sys.stdout.write(text.getvalue())

    if a.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4.5))
        for A in amplitudes:
            freqs = sorted(f for B, f in rates if B == A)
            ms = [stats[(A, f)][1] for f in freqs]
            ses = [stats[(A, f)][2] if math.isfinite(stats[(A, f)][2]) else 0.0 for f in freqs]
            line = ax.errorbar(freqs, ms, yerr=ses, marker="o", capsize=3, label="A = %g m/s (n = %s)" %
                               (A, "/".join(str(stats[(A, f)][0]) for f in freqs)))
            c = crossings[A]
            if c is not None:
                f0, se, _, (_, slope, fm, rm, xs) = c  # the line over its fit window
                ax.plot(xs, [rm + slope * (x - fm) for x in xs], "--", color=line[0].get_color(), lw=1)
                ax.errorbar([f0], [0.0], xerr=[se], fmt="s", color=line[0].get_color(), capsize=4)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("f [Hz]")
        ax.set_ylabel("initial rise rate [d/s] (mean +- s.e.)")
        ax.set_title(a.title or "rise/sink boundary")
        ax.legend(fontsize=8)
        fig.tight_layout()
        talus_figures.save_atomically(fig, a.out, 130)


if __name__ == "__main__":
    main()
