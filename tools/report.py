#!/usr/bin/python3
"""docs/reproduction.md from its template and the committed data.

usage: /usr/bin/python3 tools/report.py [--check] [--template FILE] [--report FILE]

Every number of the report is computed here from the committed runs under docs/figures/science/
(summary.json files, LAMMPS trajectories, theory.json), and put into docs/reproduction.in.md in
place of its {{name}} fields; the result is docs/reproduction.md (written atomically). --check
writes nothing and fails (exit 1, with a diff) when docs/reproduction.md is not what the template
and the data give, or when the template names a field that is not computed; the tests run it, so
the text and the data cannot drift. Rates are initial rise rates (y(T) - y(0)) / T in d/s
(d = 0.01 m); an ensemble's error is the standard error of the mean, s / sqrt(n).
"""
import argparse
import collections
import csv
import difflib
import glob
import json
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import boundary  # noqa: E402  (tools/, next to this script)
import compare_ensembles  # noqa: E402
import lammps_vs_talus  # noqa: E402
import talus_figures  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCIENCE = os.path.join(ROOT, "docs", "figures", "science")
TEMPLATE = os.path.join(ROOT, "docs", "reproduction.in.md")
REPORT = os.path.join(ROOT, "docs", "reproduction.md")
D = 0.01  # bed disc diameter [m]
D_ = D
STAYS = 0.5  # |rate| <= this [d/s]: the intruder stays (the one-seed diagram's rule)


def fail(message):
    sys.exit("report.py: " + message)


# --- reading -----------------------------------------------------------------------------------

def summaries(directory):
    """The usable summary.json records of a phase_diagram output directory (or of a folder of runs)."""
    files = sorted(glob.glob(os.path.join(SCIENCE, directory, "runs", "*", "summary.json")) or
                   glob.glob(os.path.join(SCIENCE, directory, "*", "summary.json")) or
                   glob.glob(os.path.join(SCIENCE, directory, "summary.json")))
    if not files:
        fail("%s: no runs with a summary.json" % os.path.join("docs/figures/science", directory))
    records = []
    for path in files:
        with open(path) as f:
            j = json.load(f)
        if not talus_figures.usable_run(j):
            continue
        records.append(j)
    return records


def rates(directory):
    """(A, f) -> [rate in d/s], in seed order."""
    out = {}
    for j in sorted(summaries(directory), key=lambda j: (j["amplitude"], j["frequency"], j["seed"])):
        out.setdefault((float(j["amplitude"]), float(j["frequency"])), []).append(j["initial_rise_rate"] / D)
    return out


def one(directory, amplitude, frequency):
    """The rates of one point of a directory (fails if the point is missing)."""
    r = rates(directory).get((float(amplitude), float(frequency)))
    if not r:
        fail("%s: no runs at A = %g m/s, f = %g Hz" % (directory, amplitude, frequency))
    return r


def has_lammps(directory):
    """Whether `directory` (under docs/figures/science) holds LAMMPS trajectories."""
    return bool(glob.glob(os.path.join(SCIENCE, directory, "seed_*.txt.gz")))


def lammps_rates(directory, duration=0.5):
    """The rates of LAMMPS's seed_<k>.txt.gz trajectories of `duration` seconds, in seed order."""
    out = []
    for path in sorted(glob.glob(os.path.join(SCIENCE, directory, "seed_*.txt.gz")),
                       key=lambda p: int(re.search(r"seed_(\d+)", p).group(1))):
        rate = lammps_vs_talus.lammps_rate(path, duration)
        if rate is None:
            fail("%s: ends before %g s" % (os.path.relpath(path, ROOT), duration))
        out.append(rate / D)
    if not out:
        fail("%s: no LAMMPS trajectories" % directory)
    return out


# --- numbers as text ---------------------------------------------------------------------------

def number(v, digits=2):
    return "%+.*f" % (digits, v)


mean_se = talus_figures.mean_se


def ensemble(values, digits=2):
    """'+0.75 ± 0.17' (mean ± standard error)."""
    m, se = mean_se(values)
    return "%s ± %.*f" % (number(m, digits), digits, se)


def shift_z(a, b):
    """z of mean(b) - mean(a): the shift over its combined standard error."""
    (ma, sa), (mb, sb) = mean_se(a), mean_se(b)
    return (mb - ma) / math.hypot(sa, sb)


def difference(a, b, digits=2):
    """b - a with its combined error and z."""
    ma, sa = mean_se(a)
    mb, sb = mean_se(b)
    se = math.hypot(sa, sb)
    return "%s ± %.*f (z = %+.1f)" % (number(mb - ma, digits), digits, se, shift_z(a, b))


def point(A, f):
    return "(%g, %g)" % (A, f)


# --- the sections --------------------------------------------------------------------------------

def one_seed_diagram(v):
    """Claims (i), (ii), A_min from the full-scale one-seed diagram (Gear at 5e-7 s, 1.5 s)."""
    runs = summaries("full20k/sweep")
    seed0 = {(j["amplitude"], j["frequency"]): j["initial_rise_rate"] / D for j in runs if j["seed"] == 0}
    v["diagram_points"] = str(len(seed0))
    low = {k: r for k, r in seed0.items() if k[0] <= 1.0}
    sink = [k for k, r in low.items() if r < -STAYS]
    lowest = min(low, key=low.get)
    v["claim_i"] = "%d points at A <= 1 m/s: %d sink; lowest rate %s d/s at %s" % (
        len(low), len(sink), number(low[lowest]), point(*lowest))
    v["claim_i_verdict"] = "**agrees**" if not sink else "**disagrees**"
    ii = {k: r for k, r in seed0.items() if k[0] >= 1.0 and k[1] <= 10.0}
    rising = [k for k, r in ii.items() if r > STAYS]
    others = ", ".join("%s %s" % (point(*k), number(ii[k])) for k in sorted(ii) if ii[k] <= STAYS)
    eight = [k for k in ii if k[1] <= 8.0]
    v["claim_ii"] = "%d of %d points at A >= 1 m/s, f <= 10 Hz rise; not: %s" % (len(rising), len(ii), others or "none")
    v["claim_ii_verdict"] = ("**agrees for f <= 8 Hz** (%d of %d)" % (sum(1 for k in eight if ii[k] > STAYS), len(eight))
                             if all(ii[k] > STAYS for k in eight) else "**partly**")
    second = [j for j in runs if j["seed"] == 1 and j["amplitude"] == 4.0 and j["frequency"] == 8.0]
    v["claim_ii_second_seed"] = number(second[0]["initial_rise_rate"] / D) if second else "-"
    half = {k: r for k, r in seed0.items() if k[0] == 0.5}
    up = [k for k in sorted(half) if half[k] > STAYS]
    v["claim_amin"] = "%d points at A = 0.5 m/s: %d rise (%s)" % (
        len(half), len(up), ", ".join("%s %s" % (point(*k), number(half[k])) for k in up) or "none")


    rise_speed(v, seed0)


def rise_speed(v, seed0):
    """The cavity model's rise rate v_rise = alpha sqrt(g / 2D) d tan(theta) = 2 f_c d tan(theta), one number
    for every A and f <= f_c (theta = 45 degrees, the paper's), against the one-seed diagram's rising points."""
    with open(os.path.join(SCIENCE, "bounds", "full20k", "theory.json")) as f:
        f_c = json.load(f)["f_c"]
    model = 2.0 * f_c * math.tan(math.radians(45.0))  # d/s
    rising = {k: r for k, r in seed0.items() if k[0] >= 1.0 and k[1] <= f_c and r > STAYS}
    if not rising:
        fail("full20k/sweep: no rising point at A >= 1 m/s, f <= f_c")
    lo, hi = min(rising.values()), max(rising.values())
    by_f = sorted(k for k in rising if k[0] == 2.0)
    by_A = sorted(k for k in rising if k[1] == min(f for _, f in rising))
    v["model_rise_speed"] = "%.0f" % model
    v["claim_rise_speed"] = (
        "one seed, full scale, the %d rising points at A >= 1 m/s, f <= f_c: %.1f to %.1f d/s; at A = 2 m/s from %s "
        "(%g Hz) to %s (%g Hz); at %g Hz from %s (A = %g m/s) to %s (A = %g m/s)" % (
            len(rising), lo, hi, number(rising[by_f[0]], 1), by_f[0][1], number(rising[by_f[-1]], 1), by_f[-1][1],
            by_A[0][1], number(rising[by_A[0]], 1), by_A[0][0], number(rising[by_A[-1]], 1), by_A[-1][0]))
    v["claim_rise_speed_verdict"] = (
        "**disagrees**: the rate changes %.0f-fold with A and f; %.0f d/s is met only at low f and large A" % (hi / lo, model)
        if hi / lo > 2.0 else "**agrees**: one rate within a factor 2")


def cavity_numbers(v):
    with open(os.path.join(SCIENCE, "bounds", "full20k", "theory.json")) as f:
        t = json.load(f)
    v["model_f_c"] = "%.2f" % t["f_c"]
    v["model_A_min"] = "%.2f" % t["A_min"]
    v["model_g_c"] = "%.0f" % t["g_c_from_phi_epsilon"]


def interpolated_crossing(stats, A):
    """The zero of the straight line through the two frequencies that bracket the first change of sign of
    the mean rate at amplitude A: a check of the fitted line's shape, not of the statistics."""
    means = sorted((f, stats[(B, f)][1]) for B, f in stats if B == A)
    for (f1, m1), (f2, m2) in zip(means, means[1:]):
        if m1 > 0.0 >= m2:
            return f1 + m1 / (m1 - m2) * (f2 - f1)
    fail("boundary/sweep: no change of sign at A = %g m/s" % A)


def boundary_section(v):
    """Item 1: the boundary at each amplitude with bootstrap errors and the constancy tests."""
    r = boundary.read_runs([os.path.join(SCIENCE, "boundary", "sweep")])
    stats = boundary.point_statistics(r)
    crossings = boundary.bootstrap_crossings(r, stats, 2000)
    amplitudes = sorted({A for A, _ in r})
    rows, tests = boundary.crossing_tables(amplitudes, stats, crossings)
    lines = ["| A [m/s] | mean rate [d/s] at f [Hz] (seeds per point) | f0 [Hz] | A omega0 [m/s²] | "
             "f0 interpolated [Hz] |", "|---|---|---|---|---|"]
    found = []
    for A in amplitudes:
        cells = ", ".join("%g: %s" % (f, ensemble(r[(A, f)])) for B, f in sorted(r) if B == A)
        seeds = "/".join(sorted({str(stats[k][0]) for k in stats if k[0] == A}))
        c = crossings[A]
        if c is None:
            lines.append("| %g | %s (%s) | no change of sign | - | - |" % (A, cells, seeds))
            continue
        f0, se = c[0], c[1]
        found.append((A, f0, se))
        lines.append("| %g | %s (%s) | %.2f ± %.2f | %.0f ± %.0f | %.2f |" % (
            A, cells, seeds, f0, se, 2 * math.pi * f0 * A, 2 * math.pi * se * A, interpolated_crossing(stats, A)))
    v["boundary_table"] = "\n".join(lines)
    # Claim (ii) on the ensembles: the boundary's points at A >= 1 m/s, f <= 10 Hz.
    ii = sorted(k for k in stats if k[0] >= 1.0 and k[1] <= 10.0)
    sinking = [k for k in ii if stats[k][1] + 2 * stats[k][2] < 0.0]
    v["claim_ii_ensemble"] = ", ".join("%s %s" % (point(*k), ensemble(r[k])) for k in ii)
    if sinking:
        v["claim_ii_verdict"] = "**disagrees at A = %s m/s**: %s sink%s by two errors or more in 4 seeds; %s in the one-seed diagram" % (
            "/".join(sorted({"%g" % k[0] for k in sinking})), ", ".join(point(*k) for k in sinking),
            "" if len(sinking) > 1 else "s", v["claim_ii_verdict"].replace("**", ""))
    v["boundary_amplitudes"] = ", ".join("%g" % A for A, _, _ in found)
    v["boundary_runs"] = str(sum(len(x) for x in r.values()))
    names = {"f0": "f0 (the paper's f_c)", "A_omega0": "A omega0 (the paper's g_c)", "A_omega0_sq": "A omega0²"}
    units = {"f0": "Hz", "A_omega0": "m/s²", "A_omega0_sq": "m/s³"}
    t = ["| constant along the boundary? | weighted mean | chi² | dof | p |", "|---|---|---|---|---|"]
    for q, mean, se, chi2, dof, p in tests[1:]:
        t.append("| %s | %s ± %s %s | %s | %s | %s |" % (names[q], mean, se, units[q], chi2, dof, p))
    v["constancy_table"] = "\n".join(t)
    g = [(A, 2 * math.pi * f0 * A, 2 * math.pi * se * A) for A, f0, se in found]
    v["_boundary_g"] = g
    v["boundary_g_c"] = ", ".join("%.0f ± %.0f m/s² (A = %g m/s)" % (x, s, A) for A, x, s in g)
    v["boundary_paper_distance"] = ", ".join("%.0f" % ((x - 120.0) / math.hypot(s, 5.0)) for _, x, s in g)
    v["boundary_f0"] = ", ".join("%.1f ± %.1f Hz (A = %g m/s)" % (f0, se, A) for A, f0, se in found)
    with open(os.path.join(SCIENCE, "bounds", "full20k", "theory.json")) as f:
        f_c = json.load(f)["f_c"]
    above = [A for A, f0, se in found if f0 - 2 * se > f_c]
    below = [A for A, f0, se in found if f0 + 2 * se < f_c]
    p = {q: float(p) for q, mean, se, chi2, dof, p in tests[1:]}
    moves = p.get("f0", 1.0) < 0.05

    def amplitudes_text(As):
        return ", ".join("%g" % A for A in As) + " m/s"

    if len(above) == len(found):
        verdict = "**disagrees**: rising goes on above f_c at every amplitude"
    elif above:
        verdict = "**disagrees at A = %s**: rising goes on above f_c there%s" % (
            amplitudes_text(above), "; at A = %s it ends below f_c" % amplitudes_text(below) if below else "")
    else:
        verdict = "**agrees**: no crossing above f_c"
    v["claim_fc_verdict"] = verdict + (
        "; the crossing moves with A (p = %.1g for one f0), not the one frequency of the model" % p["f0"] if moves else "")
    paper_out = all(abs(x - 120.0) > 2 * math.hypot(s_, 5.0) for _, x, s_ in g)
    kept = [names[q] for q, mean, se, chi2, dof, pv in tests[1:] if float(pv) >= 0.05]
    gone = [names[q] for q, mean, se, chi2, dof, pv in tests[1:] if float(pv) < 0.05]
    grows = all(b_[1] > a_[1] for a_, b_ in zip(g, g[1:]))
    spread = {q: (max(x) - min(x)) / (sum(x) / len(x)) for q, x in (
        ("f0", [f0 for _, f0, _ in found]), ("A_omega0", [x for _, x, _ in g]),
        ("A_omega0_sq", [2 * math.pi * f0 * 2 * math.pi * f0 * A for A, f0, _ in found]))}
    least = min(tests[1:], key=lambda t: float(t[3]))[0]
    v["_constancy_kept"] = kept
    # Which amplitude makes A omega0 fail: its constancy with each amplitude left out.
    left_out = []
    for A_out, _, _ in g if len(g) > 2 else []:
        rest = [(x, s_) for A, x, s_ in g if A != A_out]
        w = [1.0 / s_ ** 2 for _, s_ in rest]
        mean = sum(wi * x for wi, (x, _) in zip(w, rest)) / sum(w)
        chi2 = sum(((x - mean) / s_) ** 2 for x, s_ in rest)
        left_out.append("without A = %g m/s: %.0f ± %.0f m/s², p = %.2g" % (
            A_out, mean, 1.0 / math.sqrt(sum(w)), boundary.chi2_survival(chi2, len(rest) - 1)))
    v["boundary_left_out"] = ("A omega0's constancy with one amplitude left out: " + "; ".join(left_out) + ".") if left_out else ""
    v["boundary_reading"] = (
        "The paper's g_c = A omega0 would be one number; here it %s with A. Rejected as constant along the boundary "
        "(p < 0.05): %s; not rejected: %s (%d amplitudes: %d degree%s of freedom). Closest to constant: %s, which spreads "
        "by %.0f %% of its mean over the amplitudes (f0 by %.0f %%, A omega0² by %.0f %%)." % (
            "grows" if grows else "changes", ", ".join(gone) or "none", ", ".join(kept) or "none", len(found),
            len(found) - 1, "" if len(found) == 2 else "s", names[least], 100 * spread[least], 100 * spread["f0"],
            100 * spread["A_omega0_sq"]))
    v["claim_gc_verdict"] = ("**disagrees**" if paper_out else "**partly**") + (
        ", and A omega0 is not constant (p = %.1g)" % p["A_omega0"] if p.get("A_omega0", 1.0) < 0.05 else "")


def equivalence_section(v):
    lines = ["| point (A, f) | Gear 5e-7 s | verlet-implicit 1.75e-5 s | difference (z) |", "|---|---|---|---|"]
    for A, f in ((2, 5), (2, 12), (2, 20)):
        g, i = one("equivalence/gear", A, f), one("equivalence/vif", A, f)
        lines.append("| %s, 6,000 discs, 0.5 s | %s (%d) | %s (%d) | %s |" % (point(A, f), ensemble(g), len(g), ensemble(i), len(i),
                                                                         difference(g, i)))
    g, i = one("equivalence/full20k/gear", 2, 5), one("equivalence/full20k/vif", 2, 5)
    lines.append("| (2, 5), 20,000 discs, 0.3 s | %s (%d) | %s (%d) | %s |" % (ensemble(g), len(g), ensemble(i), len(i), difference(g, i)))
    v["equivalence_table"] = "\n".join(lines)


def lammps_section(v):
    """Item 5: the 600-disc bed in talus (both laws) and LAMMPS (at 5e-7 s and at 2.5e-7 s)."""
    lines = ["| point (A, f) | talus, paper's law | talus, LAMMPS's law | LAMMPS 5e-7 s | LAMMPS 2.5e-7 s | "
             "LAMMPS 2.5e-7 s - talus, same law | law's effect in talus |", "|---|---|---|---|---|---|---|"]
    fine_z = []
    for A, f in ((1, 2.5), (2, 10), (4, 20)):
        base = "lammps600/A%g_f%g" % (A, f)
        if not os.path.isdir(os.path.join(SCIENCE, base)):
            continue
        tp = one(base + "/talus", A, f)
        tl = one(base + "/talus-lammps-granular", A, f)
        coarse = os.path.join(SCIENCE, base, "lammps")
        lm = lammps_rates(base + "/lammps") if os.path.isdir(coarse) else None
        fine = lammps_rates(base + "/lammps-dt2.5e-7") if os.path.isdir(os.path.join(SCIENCE, base, "lammps-dt2.5e-7")) else None
        if fine and len(fine) < len(tl):
            fine = None  # the step study's first seeds only: not the comparison
        if fine:
            fine_z.append((point(A, f), shift_z(tl, fine)))
        lines.append("| %s | %s (%d) | %s (%d) | %s | %s | %s | %s |" % (
            point(A, f), ensemble(tp), len(tp), ensemble(tl), len(tl), "%s (%d)" % (ensemble(lm), len(lm)) if lm else "-",
            "%s (%d)" % (ensemble(fine), len(fine)) if fine else "-", difference(tl, fine) if fine else "-", difference(tp, tl)))
    v["lammps_table"] = "\n".join(lines)
    agree = [(pt, z) for pt, z in fine_z if abs(z) < 2.0]
    v["_lammps_z"] = fine_z
    if fine_z:
        v["lammps_verdict"] = (
            "With LAMMPS at 2.5e-7 s and both codes on the same law, the codes agree within two combined errors at %d of "
            "%d points (z = %s)." % (len(agree), len(fine_z), ", ".join("%+.1f at %s" % (z, pt) for pt, z in fine_z)))
    else:
        v["lammps_verdict"] = "LAMMPS at 2.5e-7 s for all 8 seeds is not in yet."
    steps = []
    for A, f in ((1, 2.5), (2, 10), (4, 20)):
        base = "lammps600/A%g_f%g" % (A, f)
        if all(os.path.isdir(os.path.join(SCIENCE, base, d)) for d in ("lammps", "lammps-dt2.5e-7")):
            fine = lammps_rates(base + "/lammps-dt2.5e-7")
            coarse = lammps_rates(base + "/lammps")[:len(fine)]
            steps.append("%s %s" % (point(A, f), difference(coarse, fine)))
    v["lammps_dt"] = "LAMMPS at 2.5e-7 s minus LAMMPS at 5e-7 s, the same seeds: " + "; ".join(steps)
    control = "lammps600/A4_f20/talus-lammps-granular-dt2.5e-6"
    if has_runs(control):
        small = one(control, 4, 20)
        v["lammps_talus_dt"] = (
            "At the sinking point talus on LAMMPS's law at 2.5e-6 s instead of its 1e-5 s gives %s d/s (%d seeds; "
            "minus 1e-5 s: %s; LAMMPS at 2.5e-7 s minus it: %s)." % (
                ensemble(small), len(small), difference(one("lammps600/A4_f20/talus-lammps-granular", 4, 20), small),
                difference(small, lammps_rates("lammps600/A4_f20/lammps-dt2.5e-7"))))
    else:
        v["lammps_talus_dt"] = ""
    lammps_3000(v)


def lammps_3000(v):
    """Item 5 on a bed of a few thousand discs: 3,000 discs, LAMMPS at its converged 2.5e-7 s."""
    lines = ["| point (A, f) | talus, paper's law | talus, LAMMPS's law | LAMMPS 2.5e-7 s | LAMMPS 2.5e-7 s - talus, same law | "
             "law's effect in talus |", "|---|---|---|---|---|---|"]
    zs = []
    for A, f in ((1, 2.5), (2, 10), (4, 20)):
        base = "lammps3000/A%g_f%g" % (A, f)
        if not os.path.isdir(os.path.join(SCIENCE, base)):
            continue
        tp, tl = one(base + "/talus", A, f), one(base + "/talus-lammps-granular", A, f)
        lm = lammps_rates(base + "/lammps-dt2.5e-7")
        finest = lammps_rates(base + "/lammps-dt1.25e-7") if has_lammps(base + "/lammps-dt1.25e-7") else lm
        zs.append((point(A, f), shift_z(tl, finest)))  # LAMMPS at the finest step it ran there
        lines.append("| %s | %s (%d) | %s (%d) | %s (%d) | %s | %s |" % (
            point(A, f), ensemble(tp), len(tp), ensemble(tl), len(tl), ensemble(lm), len(lm), difference(tl, lm),
            difference(tp, tl)))
    v["_lammps3000_z"] = zs
    if not zs:
        v["lammps3000_table"] = ""
        v["lammps3000_verdict"] = "The 3,000-disc comparison is not in yet."
        return
    v["lammps3000_table"] = "\n".join(lines)
    agree = sum(1 for _, z in zs if abs(z) < 2.0)
    finer = [pt for (pt, _), (A, f) in zip(zs, ((1, 2.5), (2, 10), (4, 20)))
             if has_lammps("lammps3000/A%g_f%g/lammps-dt1.25e-7" % (A, f))]
    step = (" (LAMMPS at its finest step: 1.25e-7 s at %s, 2.5e-7 s elsewhere)" % ", ".join(finer)) if finer else ""
    v["lammps3000_verdict"] = (
        "On the same law%s the codes agree within two combined errors at %d of %d points (z = %s)." % (
            step, agree, len(zs), ", ".join("%+.1f at %s" % (z, pt) for pt, z in zs)))
    control = "lammps3000/A1_f2.5/talus-lammps-granular-dt5e-6"
    if has_runs(control):
        small = one(control, 1, 2.5)
        base = "lammps3000/A1_f2.5"
        v["lammps3000_verdict"] += (
            " talus's own step at the rising point: on LAMMPS's law at 5e-6 s instead of its 2e-5 s, %s d/s (%d seeds; "
            "minus 2e-5 s: %s; LAMMPS minus it: %s)." % (
                ensemble(small), len(small), difference(one(base + "/talus-lammps-granular", 1, 2.5), small),
                difference(small, lammps_rates(base + "/lammps-dt2.5e-7"))))
    finer = "lammps3000/A1_f2.5/lammps-dt1.25e-7"
    if has_lammps(finer):
        base = "lammps3000/A1_f2.5"
        fine, coarse = lammps_rates(finer), lammps_rates(base + "/lammps-dt2.5e-7")
        v["lammps3000_verdict"] += (
            " LAMMPS's own step there: at 1.25e-7 s instead of 2.5e-7 s, %s d/s (%d seeds, the same kicks; minus "
            "2.5e-7 s: %s; minus talus on the same law: %s)." % (
                ensemble(fine), len(fine), difference(coarse, fine),
                difference(one(base + "/talus-lammps-granular", 1, 2.5), fine)))


def crossing_of(points):
    """f0 ± se (Hz) of {(A, f): rates} at one amplitude, or None (boundary.py's fit and bootstrap)."""
    stats = boundary.point_statistics(points)
    c = boundary.bootstrap_crossings(points, stats, 2000)
    (A,) = {A for A, _ in points}
    return (c[A][0], c[A][1]) if c[A] is not None else None


# (label, directory, control label): the changes of the controls section, each beside its control.
CHANGES = [
    ("the paper's model (the reference)", "controls/reference", None),
    ("intruder rotation locked", "controls/lock", "the paper's model (the reference)"),
    ("e = 0.8 (a = 7.98e-5 s)", "controls/e08", "the paper's model (the reference)"),
    ("bed settled again, sphere masses", "controls/resettled", "the paper's model (the reference)"),
    ("disc masses (bed settled again)", "controls/disc", "bed settled again, sphere masses"),
    ("strokes centred on the start", "controls/centred", "the paper's model (the reference)"),
    ("Gear at the paper's 1e-6 s", "controls/gear1e-6", "the paper's model (the reference)"),
    ("bed made with the paper's law (3 s)", "controls/friction", "the paper's model (the reference)"),
]
CONTROL_POINTS = ((2.0, 12.0), (2.0, 20.0))


def has_runs(directory):
    return bool(glob.glob(os.path.join(SCIENCE, directory, "runs", "*", "summary.json")))


def controls_section(v):
    """Item 2: each change at the two points around the A = 2 m/s boundary of the 6,000-disc bed."""
    data = {}
    for label, directory, _ in CHANGES:
        if not has_runs(directory):
            continue
        data[label] = {k: one(directory, *k) for k in CONTROL_POINTS}
    lines = ["| change | 12 Hz | 20 Hz | shift at 12 Hz | shift at 20 Hz | f0 [Hz] | A omega0 [m/s²] |",
             "|---|---|---|---|---|---|---|"]
    shifts = []
    for label, directory, control in CHANGES:
        if label not in data:
            continue
        r = data[label]
        c = crossing_of(r)
        cells = [ensemble(r[k]) + " (%d)" % len(r[k]) for k in CONTROL_POINTS]
        if control is None:
            cells += ["-", "-"]
        else:
            cells += [difference(data[control][k], r[k]) for k in CONTROL_POINTS]
            shifts.append((label, control, c))
        f0 = "%.1f ± %.1f" % c if c else "no crossing"
        g = "%.0f ± %.0f" % (2 * math.pi * 2.0 * c[0], 2 * math.pi * 2.0 * c[1]) if c else "-"
        lines.append("| %s | %s | %s | %s |" % (label, " | ".join(cells), f0, g))
    v["controls_table"] = "\n".join(lines)
    # The undriven controls: does a changed bed move the intruder by itself?
    rest = []
    for label, directory in (("paper's bed", "controls/rest"), ("disc masses", "controls/disc-rest"),
                             ("bed made with the paper's law", "controls/friction-rest")):
        if glob.glob(os.path.join(SCIENCE, directory, "runs", "*", "summary.json")):
            r = one(directory, 0.0, 12.0)
            rest.append("%s %s d/s (%d seeds)" % (label, ", ".join("%+.1e" % x for x in r), len(r)))
    v["controls_rest"] = ("Undriven (A = 0) controls, 0.5 s: " + "; ".join(rest) + ".") if rest else ""
    moves = []
    for label, control, c in shifts:
        ref = crossing_of(data[control])
        if c and ref:
            moves.append("%s: %s Hz (z = %+.1f)" % (label, number(c[0] - ref[0], 1), (c[0] - ref[0]) / math.hypot(c[1], ref[1])))
    v["controls_reading"] = ("Shifts of f0 against each change's control: " + "; ".join(moves) + ".") if moves else ""
    # Which changes move the rates by two combined errors or more, and in which direction.
    significant, toward = [], []
    v["_controls"] = (data, {})  # for the conclusion: the runs and each change's z at the control points
    for label, control, _ in shifts:
        zs = [shift_z(data[control][k], data[label][k]) for k in CONTROL_POINTS]
        v["_controls"][1][label] = zs
        if max(abs(z) for z in zs) >= 2.0:
            significant.append("%s (z = %s at 12 and 20 Hz)" % (label, " and ".join("%+.1f" % z for z in zs)))
        if min(zs) <= -2.0:
            toward.append(label)
    if "Gear at the paper's 1e-6 s" in data:
        g = data["Gear at the paper's 1e-6 s"]
        stable = {k: one("equivalence/gear", *k) for k in CONTROL_POINTS}
        c1, c2 = crossing_of(g), crossing_of(stable)
        v["gear_step"] = (
            " Against Gear at its stable 5e-7 s (the equivalence study's 8 seeds), Gear at 1e-6 s gives %s at 12 Hz and %s at "
            "20 Hz; f0 %s (5e-7 s: %.1f ± %.1f Hz)." % (
                difference(stable[(2.0, 12.0)], g[(2.0, 12.0)]), difference(stable[(2.0, 20.0)], g[(2.0, 20.0)]),
                "%s Hz (z = %+.1f)" % (number(c1[0] - c2[0], 1), (c1[0] - c2[0]) / math.hypot(c1[1], c2[1])) if c1 and c2 else "-",
                c2[0], c2[1]) if c2 else "")
    else:
        v["gear_step"] = ""
    paper_f = 120.0 / (2 * math.pi * 2.0)
    v["controls_verdict"] = (
        "Changes that move the rates by two combined errors or more: %s. %s" %
        ("; ".join(significant) or "none",
         ("Towards the paper's boundary (f = g_c / (2 pi A) = %.1f Hz at A = 2 m/s, i.e. lower rates): %s." %
          (paper_f, ", ".join(toward))) if toward else
         "None moves the boundary towards the paper's (f = g_c / (2 pi A) = %.1f Hz at A = 2 m/s, which would need lower "
         "rates at both points)." % paper_f))


def gear_full_scale(v):
    """Gear at the paper's 1e-6 s on the full bed at A = 2 m/s, beside the boundary sweep's runs at the same points."""
    if not has_runs("boundary/gear1e-6"):
        v["gear_full"], v["_gear_full_z"] = "not run yet", []
        return
    sweep = rates("boundary/sweep")
    gear = rates("boundary/gear1e-6")
    points = sorted(gear)
    if any(k not in sweep for k in points):
        fail("boundary/gear1e-6: a point the boundary sweep does not have")
    cells = ["%g Hz %s (%d seeds) against %s, a shift of %s" % (k[1], ensemble(gear[k]), len(gear[k]), ensemble(sweep[k]),
                                                                 difference(sweep[k], gear[k])) for k in points]
    v["_gear_full_z"] = [shift_z(sweep[k], gear[k]) for k in points]  # > 0: faster rise, the boundary moves up (away from the paper's)
    reference = {k: x for k, x in sweep.items() if k[0] == 2.0}
    c_ref = crossing_of(reference)
    c_gear = crossing_of(gear) if len(points) > 1 else None
    if c_gear:
        shift = c_gear[0] - c_ref[0]
        tail = ("; f0 = %.1f ± %.1f Hz (A omega0 = %.0f ± %.0f m/s²) against the sweep's %.1f ± %.1f Hz, a shift of "
                "%s Hz (z = %+.1f)" % (c_gear[0], c_gear[1], 4 * math.pi * c_gear[0], 4 * math.pi * c_gear[1],
                                       c_ref[0], c_ref[1], number(shift, 1), shift / math.hypot(c_gear[1], c_ref[1])))
    elif len(points) == 1:
        # One frequency: the shift of the rate moves the crossing along the sweep's own line.
        stats = boundary.point_statistics(reference)
        line = boundary.fit_crossing([(f, stats[(A, f)][1], stats[(A, f)][2]) for A, f in sorted(stats)])
        (ma, sa), (mb, sb) = mean_se(sweep[points[0]]), mean_se(gear[points[0]])
        shift, se = -(mb - ma) / line[1], math.hypot(sa, sb) / abs(line[1])
        tail = ("; along the sweep's line through the crossing (%.2f d/s per Hz) that moves f0 by %s ± %.1f Hz, to "
                "%.1f Hz (A omega0 = %.0f m/s²; the line's own error not included)" % (
                    line[1], number(shift, 1), se, c_ref[0] + shift, 4 * math.pi * (c_ref[0] + shift)))
    else:
        tail = "; no change of sign between them"
    # The 6,000-disc controls rate 0.5 s; the full bed's runs are 1.5 s: the same points over their first 0.5 s.
    early = []
    for k in points:
        e = {name: early_rates(directory, k, 0.5) for name, directory in (("sweep", "boundary/sweep"),
                                                                           ("gear", "boundary/gear1e-6"))}
        early.append("%g Hz %s against %s, a shift of %s" % (k[1], ensemble(e["gear"]), ensemble(e["sweep"]),
                                                            difference(e["sweep"], e["gear"])))
    v["gear_full"] = "; ".join(cells) + tail + ". Over the first 0.5 s (the controls' window): " + "; ".join(early)


def early_rates(directory, key, window):
    """The rates of a point's runs over their first `window` seconds (from the trajectories), in d/s."""
    runs = compare_ensembles.load(os.path.join(SCIENCE, directory), D).get(key)
    if not runs:
        fail("%s: no runs at %s" % (directory, point(*key)))
    return [compare_ensembles.interpolate(times, rise, window) / window for _, times, rise in runs]


def gear_long_runs(v):
    """Gear's step on the 6,000-disc bed over the full bed's 1.5 s: separates the run's length from the bed's size."""
    if not (has_runs("controls/long-reference") and has_runs("controls/long-gear1e-6")):
        v["gear_long"], v["_gear_long_z"] = "not run yet", None
        return
    k = (2.0, 12.0)
    ref, gear = one("controls/long-reference", *k), one("controls/long-gear1e-6", *k)
    ref_early, gear_early = early_rates("controls/long-reference", k, 0.5), early_rates("controls/long-gear1e-6", k, 0.5)
    v["_gear_long_z"] = shift_z(ref, gear)
    v["gear_long"] = ("over 1.5 s, Gear at 1e-6 s gives %s (%d seeds) against verlet-implicit's %s, a shift of %s; over the "
                      "same runs' first 0.5 s %s against %s, a shift of %s" % (
                          ensemble(gear), len(gear), ensemble(ref), difference(ref, gear), ensemble(gear_early),
                          ensemble(ref_early), difference(ref_early, gear_early)))


def bed_metrics(directory):
    """The bed of a run folder's bed.json (the "bed" record of an intruder summary)."""
    with open(os.path.join(SCIENCE, directory, "bed.json")) as f:
        return json.load(f)["bed"]


def friction_bed(v):
    """The bed poured and settled with the paper's law for a given time, beside the reference bed."""
    if not has_runs("controls/friction"):
        v["friction_bed"] = "not run yet"
        return
    made, ref = bed_metrics("controls/friction"), bed_metrics("controls/reference")
    rest = one("controls/friction-rest", 0.0, 12.0)
    m, se = mean_se(rest)
    v["friction_bed"] = (
        "its packing fraction is %.3f against the reference bed's %.3f, its bed %.1f d high against %.1f d with the "
        "intruder %.1f d deep against %.1f d, and it still moves with %.1e J per disc (the reference: %.0e J); "
        "undriven, its intruder moves at %s d/s (%d seeds) while the reference's moves at %s d/s" % (
            made["packing_fraction"], ref["packing_fraction"], made["bed_height_d"], ref["bed_height_d"],
            made["depth_d"], ref["depth_d"], made["kinetic_energy_per_particle"], ref["kinetic_energy_per_particle"],
            "%+.4f (s.e. %.0e)" % (m, se), len(rest), ", ".join("%+.1e" % x for x in one("controls/rest", 0.0, 12.0))))


def friction_relaxation(v):
    """A bed poured and relaxed with the paper's law: the progress lines of its failed preparation."""
    path = os.path.join(SCIENCE, "controls", "friction-relaxation", "bed600.log")
    with open(path) as f:
        text = f.read()
    lines = re.findall(r"t = ([0-9.]+) s  E/particle = ([0-9.e+-]+) J", text)
    end = re.search(r"still ([0-9.e+-]+) J after ([0-9.]+) s simulated \(target ([0-9.e+-]+) J\)", text)
    if not lines or not end:
        fail("%s: not the log of a failed frictional relaxation" % os.path.relpath(path, ROOT))
    late = [float(e) for t, e in lines if float(t) >= 0.5 * float(end.group(2))]
    v["friction_relax"] = ("after %.0f s simulated the kinetic energy is still %.1e J per disc (%.1e to %.1e J over its second "
                           "half), against the relaxation's target of %s J and the paper's rest criterion of 1e-15 J" %
                           (float(end.group(2)), float(end.group(1)), min(late), max(late), end.group(3)))


def size_and_stiffness(v):
    """The paper's D -> 2D (full scale, the same bed and mass) and E tests (reduced scale), one seed each."""
    D = {(j["amplitude"], j["frequency"], j["seed"]): j["initial_rise_rate"] / D_ for j in summaries("full20k/sweep")}
    D2 = {(j["amplitude"], j["frequency"], j["seed"]): j["initial_rise_rate"] / D_ for j in summaries("full20k/2D")}
    cells = []
    for key in sorted(D2):
        cells.append("%s seed %d: D %s, 2D %s" % (point(key[0], key[1]), key[2], number(D[key]), number(D2[key])))
    v["claim_2d"] = "; ".join(cells)
    at5 = [k for k in D2 if k[:2] == (2.0, 5.0)]
    at8 = [k for k in D2 if k[:2] == (4.0, 8.0)]
    more = all(D2[k] > D[k] + STAYS for k in at5)
    same = all(abs(D2[k] - D[k]) <= STAYS for k in at5)
    faster = all(D2[k] < D[k] - STAYS for k in at8)
    v["claim_2d_verdict"] = ("(2, 5) %s over 1.5 s; (4, 8) %s" %
                             ("**agrees**" if more else "**disagrees**: the same rate" if same else "**disagrees**",
                              "**disagrees**: 2D sinks faster in every seed" if faster else "**agrees**"))
    rises = []
    for E in ("5e6", "2e7", "1e8", "7e10"):
        (j,) = summaries("young_modulus/E" + E)
        rises.append((float(E), 100.0 * j["final_rise"]))
    values = [r for _, r in rises]
    m = sum(values) / len(values)
    sd = math.sqrt(sum((x - m) ** 2 for x in values) / (len(values) - 1))
    v["claim_E_reduced"] = ("600 discs, every body's E, M = 0.3 kg, (1, 2.5), 0.5 s, one seed: rise %s cm (mean %+.1f, sd %.1f)" %
                            (", ".join("%+.2f (E = %g Pa)" % (r, E) for E, r in rises), m, sd))
    order = [r for _, r in rises]
    monotonic = all(a < b for a, b in zip(order, order[1:])) or all(a > b for a, b in zip(order, order[1:]))
    v["claim_E_reduced_verdict"] = ("no order in E over four decades, but it sinks where the paper's rose"
                                    if not monotonic and m < 0 else "see the data")


E_TEST = "young_modulus/full20k"  # the E test at full scale: EI<E>/k<seed>/{summary.json,trajectory.csv}
E_TEST_MODULI = (("5e6", "5 MPa"), ("1e8", "100 MPa"), ("7e10", "70 GPa"))


def trajectory_columns(path, *names):
    """[(value of each named column), ...] of a trajectory CSV, one tuple per sample."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        index = [header.index(n) for n in names]
        return [tuple(float(cells[i]) for i in index) for cells in (line.split(",") for line in f)]


def drag_run(path):
    """(summary, [(t, x, rise)]) of a drag program output directory."""
    with open(os.path.join(path, "summary.json")) as f:
        j = json.load(f)
    return j, trajectory_columns(os.path.join(path, "trajectory.csv"), "t", "x", "rise")


def drag_measures(j, rows, ramp_time):
    """A drag's rise at its end [cm], its lift per 10 d of path after the ramp (least squares of
    rise against x), and its largest departure from that line [cm] (the paper's fluctuation)."""
    x0 = rows[0][1]
    late = [(x, r) for t, x, r in rows if t >= ramp_time]
    n = len(late)
    mx, mr = sum(x for x, _ in late) / n, sum(r for _, r in late) / n
    slope = sum((x - mx) * (r - mr) for x, r in late) / sum((x - mx) ** 2 for x, _ in late)
    swing = max(abs(r - (mr + slope * (x - mx))) for x, r in late)
    return {"rise": 100.0 * j["final_rise"], "lift": 10.0 * slope, "swing": 100.0 * swing,
            "path": (rows[-1][1] - x0) / D, "t": j["parameters"]["duration"]}


def intruder_overlaps(path):
    """The overlaps [m] of the intruder's contacts in a gzipped bed file (LAMMPS data, atom_style
    sphere: id type diameter density x y z; the intruder is the one atom of type 2)."""
    import gzip
    with gzip.open(path, "rt") as f:
        lines = f.read().split("\n")
    atoms = []
    for line in lines[lines.index("Atoms # sphere") + 2:]:
        c = line.split()
        if len(c) < 7:
            break
        atoms.append((int(c[1]), float(c[2]), float(c[4]), float(c[5])))
    (intruder,) = [a for a in atoms if a[0] == 2]
    gaps = [math.hypot(x - intruder[2], y - intruder[3]) - 0.5 * (d + intruder[1]) for t, d, x, y in atoms if t != 2]
    return [-g for g in gaps if g < 0]


def e_test_runs(name):
    """The drag measures of the E test's runs in young_modulus/full20k/<name>/k<seed>/, in seed order."""
    out = []
    for path in sorted(glob.glob(os.path.join(SCIENCE, E_TEST, name, "k*"))):
        j, rows = drag_run(path)
        out.append(drag_measures(j, rows, j["parameters"]["ramp_time"]))
    if not out:
        fail("%s/%s: no runs" % (E_TEST, name))
    return out


def e_test_section(v):
    """The paper's E test at full scale: M = 0.3 kg dragged at 1 m/s, the intruder's E, 4 kick seeds
    each, each on a bed prepared with it; and the 2 x 2 control that tells the E from the bed."""
    runs = {E: e_test_runs("EI" + E) for E, _ in E_TEST_MODULI}
    lines = ["| E of the intruder | its contacts' E* / the 5 MPa pair's | rise at the end [cm] | lift per 10 d | "
             "largest swing about the trend [cm] | minus 5 MPa |", "|---|---|---|---|---|---|"]
    base = [r["rise"] for r in runs["5e6"]]
    cells, zs = [], []
    for E, name in E_TEST_MODULI:
        rises = [r["rise"] for r in runs[E]]
        ratio = 2.0 / (1.0 + 5e6 / float(E))  # E* = 1 / ((1 - nu^2)/E1 + (1 - nu^2)/E2) over E / (2 (1 - nu^2))
        rel = "-" if E == "5e6" else difference(base, rises)
        if E != "5e6":
            zs.append(shift_z(base, rises))
        lines.append("| %s | %.3f | %s (%d) | %s | %.2f | %s |" % (
            name, ratio, ensemble(rises), len(rises), ensemble([r["lift"] for r in runs[E]]),
            max(r["swing"] for r in runs[E]), rel))
        cells.append("%s %s cm" % (name, ensemble(rises)))
    v["etest_table"] = "\n".join(lines)
    seeds = {len(r) for r in runs.values()}
    path = [r["path"] for rs in runs.values() for r in rs]
    v["etest_runs"] = ("%s seeds per E, %g s, %.0f d dragged" %
                       ("/".join(str(n) for n in sorted(seeds)), max(r["t"] for rs in runs.values() for r in rs),
                        sum(path) / len(path)))
    all_rises = [r["rise"] for rs in runs.values() for r in rs]
    m, _ = mean_se(all_rises)
    sd = math.sqrt(sum((x - m) ** 2 for x in all_rises) / (len(all_rises) - 1))
    v["etest_all"] = "%+.1f cm (sd %.1f cm over the %d runs; the largest swing about a run's trend %.2f cm)" % (
        m, sd, len(all_rises), max(r["swing"] for rs in runs.values() for r in rs))

    # The control: each bed with the other intruder's E. On one bed only E differs.
    grid = {("5e6", "5e6"): runs["5e6"], ("7e10", "7e10"): runs["7e10"],
            ("5e6", "7e10"): e_test_runs("bed5e6-EI7e10"), ("7e10", "5e6"): e_test_runs("bed7e10-EI5e6")}
    label = {"5e6": "5 MPa", "7e10": "70 GPa"}
    lines = ["| bed prepared with an intruder of | intruder's E in the run | rise at the end [cm] | lift per 10 d |",
             "|---|---|---|---|"]
    for bed, E in (("5e6", "5e6"), ("5e6", "7e10"), ("7e10", "7e10"), ("7e10", "5e6")):
        g = grid[(bed, E)]
        lines.append("| %s | %s | %s (%d) | %s |" % (label[bed], label[E], ensemble([r["rise"] for r in g]), len(g),
                                                    ensemble([r["lift"] for r in g])))
    v["etest_control_table"] = "\n".join(lines)
    soft_bed = intruder_overlaps(os.path.join(SCIENCE, E_TEST, "EI5e6", "bed.data.gz"))
    rigid_bed = intruder_overlaps(os.path.join(SCIENCE, E_TEST, "EI7e10", "bed.data.gz"))
    mean_soft, mean_rigid = sum(soft_bed) / len(soft_bed), sum(rigid_bed) / len(rigid_bed)
    v["etest_overlaps"] = ("%.3f d on average (%.3f d at most, %d contacts) in the 5 MPa intruder's bed and %.3f d "
                           "(%.3f d, %d) in the 70 GPa one's, %.2f times (Hertz: overlap ~ k^(-2/3), %.2f), so by "
                           "about %.3f d" % (mean_soft / D, max(soft_bed) / D, len(soft_bed), mean_rigid / D,
                                            max(rigid_bed) / D, len(rigid_bed), mean_rigid / mean_soft,
                                            2.0 ** (-2.0 / 3.0), (mean_soft - mean_rigid) / D))

    def effect(key, a, b):
        return difference([r[key] for r in grid[a]], [r[key] for r in grid[b]])

    def z_of(key, a, b):
        return shift_z([r[key] for r in grid[a]], [r[key] for r in grid[b]])

    v["etest_control"] = (
        "70 GPa minus 5 MPa on the same bed: rise %s on the 5 MPa intruder's bed, %s on the 70 GPa one; lift %s "
        "and %s. The 70 GPa intruder's bed minus the 5 MPa one's at the same E: rise %s (5 MPa), %s (70 GPa); "
        "lift %s and %s" % (
            effect("rise", ("5e6", "5e6"), ("5e6", "7e10")), effect("rise", ("7e10", "5e6"), ("7e10", "7e10")),
            effect("lift", ("5e6", "5e6"), ("5e6", "7e10")), effect("lift", ("7e10", "5e6"), ("7e10", "7e10")),
            effect("rise", ("5e6", "5e6"), ("7e10", "5e6")), effect("rise", ("5e6", "7e10"), ("7e10", "7e10")),
            effect("lift", ("5e6", "5e6"), ("7e10", "5e6")), effect("lift", ("5e6", "7e10"), ("7e10", "7e10"))))
    e_z = [z_of(k, ("5e6", "5e6"), ("5e6", "7e10")) for k in ("rise", "lift")] + \
          [z_of(k, ("7e10", "5e6"), ("7e10", "7e10")) for k in ("rise", "lift")]
    bed_z = [z_of(k, ("5e6", "5e6"), ("7e10", "5e6")) for k in ("rise", "lift")] + \
            [z_of(k, ("5e6", "7e10"), ("7e10", "7e10")) for k in ("rise", "lift")]
    v["etest_control_reading"] = (
        "On one bed the intruder's E %s (largest |z| = %.1f); between the two beds at one E %s (largest |z| = %.1f)" % (
            "moves neither the rise nor the lift by two combined errors" if max(map(abs, e_z)) < 2
            else "moves the rise or the lift by more than two combined errors",
            max(map(abs, e_z)),
            "neither differs by two combined errors" if max(map(abs, bed_z)) < 2
            else "the rise or the lift differs by more than two combined errors: the beds, not E",
            max(map(abs, bed_z))))
    # With no bed effect, each E's 8 runs over the two beds are one ensemble.
    soft = grid[("5e6", "5e6")] + grid[("7e10", "5e6")]
    rigid = grid[("5e6", "7e10")] + grid[("7e10", "7e10")]
    pooled_rise = difference([r["rise"] for r in soft], [r["rise"] for r in rigid])
    pooled_lift = difference([r["lift"] for r in soft], [r["lift"] for r in rigid])
    pooled_z = shift_z([r["rise"] for r in soft], [r["rise"] for r in rigid])
    v["etest_pooled"] = ("Both beds together (8 runs per E): a 5 MPa intruder rises %s cm, a 70 GPa one %s cm, "
                         "70 GPa minus 5 MPa %s cm; lift per 10 d %s" %
                         (ensemble([r["rise"] for r in soft]), ensemble([r["rise"] for r in rigid]), pooled_rise,
                          pooled_lift))
    (ms, _), (mr, _) = mean_se([r["rise"] for r in soft]), mean_se([r["rise"] for r in rigid])
    v["etest_reading"] = (
        "So the bed a run starts from %s, and the intruder's E %s: a rigid intruder, whose contacts are twice as "
        "stiff, rises %.0f %% %s than a 5 MPa one over %.0f d of drag (z = %+.1f); the paper's one run per E, "
        "against the runs' spread here (sd %.1f cm), could not have told" % (
            "does not matter here" if max(map(abs, bed_z)) < 2 else "matters",
            "may matter" if abs(pooled_z) >= 2 else "does not matter within two combined errors",
            100.0 * abs(mr - ms) / ms, "less" if mr < ms else "more", sum(path) / len(path), pooled_z, sd))
    v["claim_E"] = ("full scale, M = 0.3 kg dragged at 1 m/s, the intruder's E, %s: rise %s; over both beds "
                    "(8 runs per E), 70 GPa minus 5 MPa %s cm" % (v["etest_runs"], ", ".join(cells), pooled_rise))
    if abs(pooled_z) < 2 and all(abs(z) < 2 for z in zs):
        v["claim_E_verdict"] = ("**agrees**: no effect of the intruder's E within two combined errors; the rise, "
                                "%+.1f cm (sd %.1f), against the paper's 3.0 ± 0.4" % (m, sd))
    else:
        v["claim_E_verdict"] = ("**agrees at the paper's precision** (one run per E; the runs' sd here is %.1f cm), the "
                                "rise %+.1f cm against its 3.0 ± 0.4; with 8 runs per E a 70 GPa intruder rises less "
                                "(z = %+.1f)" % (sd, m, pooled_z))


LONG_RUNS = "full20k/sweep10s"  # 10 s runs, one seed per point: runs/<run>/{summary.json,trajectory_0.01s.csv}


def long_runs_grid():
    """The rows of the 10 s sweep's results.csv (phase_diagram --collect): its whole grid, a point not run yet
    `pending` with the step and duration it is to run at."""
    with open(os.path.join(SCIENCE, LONG_RUNS, "results.csv")) as f:
        return list(csv.DictReader(f))


def long_runs_cost(runs, grid):
    """The 10 s points not run yet (`grid`: long_runs_grid()), and their CPU hours at the median speed of the runs
    that are."""
    todo = [(float(r["dt"]), float(r["duration"])) for r in grid if r["status"] == "pending"]
    speed = statistics.median([j["particle_steps_per_s"] for j in runs])  # one run on one core
    particles = runs[0]["particles"]
    hours = sum(duration / step * particles / speed for step, duration in todo) / 3600
    by_step = collections.Counter(step for step, _ in todo)
    return ("the other %d (%s) are about %.0f CPU hours at the median speed of those done, %.1e particle-steps "
            "per second a run (%.0f-%.0f wall minutes a run, two at a time on the two cores)" % (
                len(todo), ", ".join("%d at %s s" % (n, ("%g" % step).replace("e-0", "e-")) for step, n in sorted(by_step.items(), reverse=True)),
                hours, speed, min(j["wall_time"] for j in runs) / 60, max(j["wall_time"] for j in runs) / 60))


def long_runs_section(v):
    """The 10 s runs done so far: how far each rose, at 1.5 s and at its end, and whether it settled."""
    runs = sorted(summaries(LONG_RUNS), key=lambda j: (j["amplitude"], j["frequency"]))
    lines = ["| point (A, f) | rise at 1.5 s [d] | at 5 s | at 10 s | depth at 10 s [d] | status at 10 s |",
             "|---|---|---|---|---|---|"]
    rising, kept_rising, sinking, kept_sinking, settled, stayed, left = 0, 0, 0, 0, 0, [], []
    depths = collections.defaultdict(list)  # A -> [(f, depth at 10 s [d])]
    low_end, low_end_time = {}, {}  # (A, f) at A <= 1 m/s -> rise at the end [d], its time: claim (i) at 10 s
    for j in runs:
        samples = trajectory_columns(os.path.join(SCIENCE, LONG_RUNS, "runs", j["run"], "trajectory_0.01s.csv"),
                                     "t", "rise", "depth")
        at_1_5, at_5, end = (min(samples, key=lambda s: abs(s[0] - t)) for t in (1.5, 5.0, samples[-1][0]))
        where = point(j["amplitude"], j["frequency"])
        if at_1_5[1] > STAYS * 1.5 * D:  # rising at 1.5 s by the one-seed diagram's rule
            rising += 1
            kept_rising += end[1] > at_1_5[1] + D
        elif at_1_5[1] < -STAYS * 1.5 * D:
            sinking += 1
            kept_sinking += end[1] < at_1_5[1] - D
        elif abs(end[1]) <= D:  # staying at 1.5 s and still within a disc of the start at the end
            stayed.append((j["amplitude"], j["frequency"]))
        else:
            left.append("%s %+.1f d" % (where, end[1] / D))
        settled += j["status"] == "settled"
        depths[j["amplitude"]].append((j["frequency"], end[2] / D))
        if j["amplitude"] <= 1.0:
            low_end[(j["amplitude"], j["frequency"])] = end[1] / D
            low_end_time[(j["amplitude"], j["frequency"])] = end[0]
        lines.append("| %s | %+.1f | %+.1f | %+.1f | %.1f | %s |" % (
            where, at_1_5[1] / D, at_5[1] / D, end[1] / D, end[2] / D, j["status"].replace("_", " ")))
    v["long_runs_table"] = "\n".join(lines)
    grid = long_runs_grid()
    v["long_runs_count"] = "%d of the %d points" % (len(runs), len(grid))
    v["long_runs_cost"] = long_runs_cost(runs, grid)
    parts = ["Of the %d runs rising at 1.5 s, %d rose more than a further disc by 10 s" % (rising, kept_rising)]
    if sinking:
        parts.append("of the %d sinking at 1.5 s, %d sank more than a further disc" % (sinking, kept_sinking))
    v["claim_long_runs"] = "%d of %d rising at 1.5 s rose over 1 d more by 10 s, %d of %d sinking sank over 1 d more (%s)" % (
        kept_rising, rising, kept_sinking, sinking, v["long_runs_count"])
    reversed_points = rising - kept_rising + sinking - kept_sinking
    if low_end:
        sank = [k for k, r in low_end.items() if r < -1.0]
        lowest = min(low_end, key=low_end.get)
        v["claim_i_10s"] = "; one seed, 10 s: %d points at A <= 1 m/s: %d sank more than a disc; lowest rise %+.1f d at %s" % (
            len(low_end), len(sank), low_end[lowest], point(*lowest))
        if sank:
            v["claim_i_verdict"] = "**disagrees**"
    else:
        v["claim_i_10s"] = ""
    half = {k[1]: r for k, r in low_end.items() if k[0] == 0.5}
    up = sorted(f for f, r in half.items() if r > 1.0)
    v["claim_amin_10s"] = ("; one seed, 10 s: %d points at A = 0.5 m/s: %d rose more than a disc (%s)" % (
        len(half), len(up), ", ".join("%s %+.1f d" % (point(0.5, f), half[f]) for f in up) or "none") if half else "")
    creeping = [f for f in up if f > 1.0]
    v["claim_amin_10s_verdict"] = ("; over 10 s %s creeps up (%s, below the rule's %.1f d/s)" % (
        ", ".join(point(0.5, f) for f in creeping),
        ", ".join("%+.1f d, %.2f d/s" % (half[f], half[f] / low_end_time[(0.5, f)]) for f in creeping), STAYS)
        if creeping else "")
    v["claim_long_runs_verdict"] = ("**agrees** at the points run (one seed each)" if not reversed_points else
                                    "**disagrees** at %d of the points run (one seed each)" % reversed_points)
    sentences = ["; ".join(parts) + (": at these points an intruder keeps going the way it started, as the paper's "
                                     "diagram assumes" if rising + sinking and not reversed_points else "")]
    if stayed or left:
        sentences.append("Of the %d staying at 1.5 s (within ±%.2f d), %d are within a disc of the start at 10 s%s%s" % (
            len(stayed) + len(left), STAYS * 1.5, len(stayed), " (%s)" % by_amplitude(stayed) if stayed else "",
            "; the others moved on: " + ", ".join(left) if left else ""))
    sentences.append("%d of the %d runs settled by 10 s (the analysis' rule), the others are still moving or at the "
                     "surface" % (settled, len(runs)))
    trends = ["A = %g m/s: %+.2f (%d frequencies)" % (A, rank_correlation(*zip(*fd)), len(fd))
              for A, fd in sorted(depths.items()) if len(fd) >= 4]
    if trends:
        sentences.append("The depth at 10 s against f at one amplitude, Spearman's rank correlation (+1: deeper at "
                         "every higher f): " + "; ".join(trends))
    v["long_runs_reading"] = ". ".join(sentences)


def by_amplitude(points):
    """(A, f) points, sorted, as 'A = 0.5 m/s at 5, 8 Hz; A = 1 m/s at 12 Hz'."""
    rows = collections.defaultdict(list)
    for A, f in sorted(points):
        rows[A].append("%g" % f)
    return "; ".join("A = %g m/s at %s Hz" % (A, ", ".join(fs)) for A, fs in rows.items())


def rank_correlation(xs, ys):
    """Spearman's rho: Pearson's correlation of the ranks (ties take their mean rank); NaN where one side is
    all ties."""
    def ranks(values):
        order = sorted(range(len(values)), key=lambda i: values[i])
        r = [0.0] * len(values)
        i = 0
        while i < len(order):
            k = i
            while k + 1 < len(order) and values[order[k + 1]] == values[order[i]]:
                k += 1
            for m in range(i, k + 1):
                r[order[m]] = (i + k) / 2.0
            i = k + 1
        return r
    try:
        return statistics.correlation(ranks(xs), ranks(ys))  # Pearson's (Python 3.10+; "ranked" is 3.12+)
    except statistics.StatisticsError:  # one side constant
        return math.nan


def size_section(v):
    """The paper's D -> 2D with errors: the 6,000-disc bed with its intruder resized (same M) and
    settled again, 8 seeds, 0.5 s, an undriven control of the resized bed."""
    if not has_runs("controls/size-2D"):
        v["size_table"], v["size_claim"], v["size_verdict"] = "(These runs are not in yet.)", "(not in yet)", "-"
        return
    lines = ["| point (A, f) | D = 6 d | 2D = 12 d, the same M, bed settled again | 2D - D |", "|---|---|---|---|"]
    verdicts, cells = [], []
    for (A, f), reference in (((2, 5), "equivalence/vif"), ((4, 8), "controls/size-D")):
        d, d2 = one(reference, A, f), one("controls/size-2D", A, f)
        lines.append("| %s | %s (%d) | %s (%d) | %s |" % (point(A, f), ensemble(d), len(d), ensemble(d2), len(d2), difference(d, d2)))
        (m1, s1), (m2, s2) = mean_se(d), mean_se(d2)
        z = (m2 - m1) / math.hypot(s1, s2)
        cells.append("%s D %s, 2D %s" % (point(A, f), ensemble(d), ensemble(d2)))
        verdicts.append((point(A, f), z))
    v["size_table"] = "\n".join(lines)
    rest = one("controls/size-2D-rest", 0, 5)
    v["size_rest"] = ", ".join("%+.1e" % x for x in rest)
    v["size_claim"] = "; ".join(cells)
    (p5, z5), (p8, z8) = verdicts
    v["size_verdict"] = ("(2, 5) %s (z = %+.1f); (4, 8) %s (z = %+.1f)" % (
        "**agrees**: 2D rises more" if z5 >= 2 else "**disagrees**: 2D does not rise more" if z5 > -2 else "**disagrees**: 2D rises less",
        z5, "**agrees**: hardly distinguishable" if abs(z8) < 2 else "**disagrees**: 2D %s" % ("sinks faster" if z8 < 0 else "rises more"),
        z8))


MASSES = (1, 2, 4, 8)


def mass_section(v):
    lines = ["| mass | undriven, bed settled for it | (4, 8), bed settled for it | (4, 8), mass changed at t = 0 |",
             "|---|---|---|---|"]
    settled = {}
    for m in MASSES:
        d = "controls/mass-resettled-M%d" % m
        if not glob.glob(os.path.join(SCIENCE, d, "runs", "*", "summary.json")):
            continue
        settled[m] = one(d, 4, 8)
        rest = one("controls/mass-rest-M%d" % m, 0, 8)
        changed = one("controls/mass-unrelaxed-M%d" % m, 4, 8) if m != 1 else settled[m]
        lines.append("| %dM | %s | %s (%d) | %s (%d) |" % (m, ", ".join("%+.1e" % x for x in rest), ensemble(settled[m]),
                                                        len(settled[m]), ensemble(changed), len(changed)))
    v["mass_table"] = "\n".join(lines) if len(settled) >= 2 else "(These runs are not in yet.)"
    v["mass_reading"] = ("Changing the mass at t = 0 instead, minus settling it first: " + "; ".join(
        "%dM %s" % (m, difference(settled[m], one("controls/mass-unrelaxed-M%d" % m, 4, 8))) for m in sorted(settled) if m != 1) +
        ".") if len(settled) >= 2 else ""
    if len(settled) >= 2:
        v["mass_claim"] = ", ".join("%dM %s" % (m, ensemble(settled[m])) for m in sorted(settled))
        order = [mean_se(settled[m])[0] for m in sorted(settled)]
        v["mass_verdict"] = ("**agrees**: the rate falls with the mass" if all(a > b for a, b in zip(order, order[1:]))
                             else "**not monotonic** in the mass")
    else:
        v["mass_claim"], v["mass_verdict"] = "(the runs are not in yet)", "-"


def conclusion(v):
    """What the disagreement with the paper's g_c comes from, as far as the controlled changes show it."""
    g = v["_boundary_g"]
    values = [x for _, x, _ in g]
    distance = [(x - 120.0) / math.hypot(s_, 5.0) for _, x, s_ in g]
    data, control_zs = v["_controls"]
    ref = crossing_of(data[CHANGES[0][0]])
    toward, away, neutral = [], [], []
    for label, zs in control_zs.items():
        if min(zs) <= -2.0:
            toward.append(label)
        elif max(zs) >= 2.0:
            away.append(label)
        else:
            neutral.append(label)
    kept = v["_constancy_kept"]
    lines = ["At full scale the boundary lies at A omega0 = %.0f-%.0f m/s² for A = %s m/s, %.0f-%.0f combined errors above "
             "the paper's 120 ± 5 m/s², and %s." % (
                 min(values), max(values), ", ".join("%g" % A for A, _, _ in g), min(distance), max(distance),
                 "none of f0, A omega0 and A omega0² is constant along it" if not kept else
                 "of f0, A omega0 and A omega0² only %s is consistent with constant along it" % " and ".join(kept))]
    z = v.get("_lammps_z", [])
    z3 = v.get("_lammps3000_z", [])
    if z:
        beds = [(z3, "3,000-disc")] if z3 else []
        beds.append((z, "600-disc"))
        agreement = ["%d of %d points of the %s bed (largest |z| = %.1f)" % (
            sum(1 for _, x in zs if abs(x) < 2.0), len(zs), name, max(abs(x) for _, x in zs)) for zs, name in beds]
        deciding = z3 or z  # the larger bed when it is in
        at_boundary = dict(deciding).get(point(2, 10))
        if all(abs(x) < 2.0 for _, x in deciding):
            lead = "The code is not the cause as far as an established code can tell: on the same law LAMMPS"
        elif at_boundary is not None and abs(at_boundary) < 2.0:
            lead = ("At the boundary point %s LAMMPS agrees with talus on the same law (z = %+.1f on the %s bed), so "
                    "as far as an established code can tell the code does not move the boundary; over all points LAMMPS"
                    % (point(2, 10), at_boundary, "3,000-disc" if z3 else "600-disc"))
        else:
            lead = "An established code does not clear the code: on the same law LAMMPS"
        lines.append("%s agrees within two combined errors at %s." % (lead, " and at ".join(agreement)))
    gear_label = "Gear at the paper's 1e-6 s"
    full_z = v.get("_gear_full_z", [])
    carried = None  # does the 6,000-disc bed's shift by Gear's step hold on the full bed?
    for label in toward:
        c = crossing_of(data[label])
        if c and ref:
            g_ref, g_new = 4 * math.pi * ref[0], 4 * math.pi * c[0]
            text = ("%s lowers A omega0 on the 6,000-disc bed from %.0f ± %.0f to %.0f ± %.0f m/s², %.0f %% of the way "
                    "to 120" % (label, g_ref, 4 * math.pi * ref[1], g_new, 4 * math.pi * c[1],
                                100 * (g_ref - g_new) / (g_ref - 120.0)))
            if label == gear_label and full_z:
                carried = (False if max(full_z) >= 2.0 else True if min(full_z) <= -2.0 else None)
                text += ("; on the full bed it does %s: %s" % (
                    "the opposite" if carried is False else "the same" if carried else "nothing beyond the errors",
                    v["gear_full"]))
                z_long = v.get("_gear_long_z")
                if carried is False and z_long is not None:
                    text += (". On the 6,000-disc bed it lowers the rate over 1.5 s as well (z = %+.1f), so the beds "
                             "differ, not the runs' length" % z_long if z_long <= -2.0 else
                             ". On the 6,000-disc bed over 1.5 s its shift is within two errors (z = %+.1f): the runs' "
                             "length may account for the difference" % z_long)
            lines.append(("Of the %d controlled changes of the model and the protocol, one moves the boundary towards "
                          "the paper's: " % (len(data) - 1) if len(toward) == 1 else "") + text + ".")
    if away:
        text = "; ".join(away)
        lines.append("%s%s move%s it the other way." % (text[0].upper(), text[1:], "s" if len(away) == 1 else ""))
    if neutral:
        lines.append("None of the others (%s) shifts the rates by two combined errors." % "; ".join(neutral))
    if toward and not (toward == [gear_label] and carried is False):
        c = crossing_of(data[toward[0]])
        rest = 4 * math.pi * c[0] - 120.0
        lines.append("What remains of the gap, %.0f m/s² (%.0f combined errors), is not explained by any change tried here." % (
            rest, rest / math.hypot(4 * math.pi * c[1], 5.0)))
    elif toward:
        lines.append("The paper's step does not move the full bed's boundary towards the paper's, and no change tried "
                     "here explains the gap at full scale.")
    else:
        lines.append("No change tried here explains the gap.")
    v["conclusion"] = " ".join(lines)


SECTIONS = [one_seed_diagram, cavity_numbers, boundary_section, equivalence_section, lammps_section, controls_section,
            gear_full_scale, gear_long_runs, friction_bed, friction_relaxation, mass_section, size_and_stiffness,
            e_test_section, long_runs_section, size_section, conclusion]


def render(template_path):
    values = {}
    for section in SECTIONS:
        section(values)
    with open(template_path) as f:
        template = f.read()
    missing = sorted(set(re.findall(r"\{\{(\w+)\}\}", template)) - set(values))
    if missing:
        fail("%s names fields that are not computed: %s" % (os.path.relpath(template_path, ROOT), ", ".join(missing)))
    header = ("<!-- Generated by tools/report.py from docs/reproduction.in.md and the data under docs/figures/science/: "
              "edit those and run /usr/bin/python3 tools/report.py -->\n")
    return header + re.sub(r"\{\{(\w+)\}\}", lambda m: values[m.group(1)], template)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="fail when docs/reproduction.md differs from what the data give")
    ap.add_argument("--template", default=TEMPLATE, help="the template (default docs/reproduction.in.md)")
    ap.add_argument("--report", default=REPORT, help="the report written or checked (default docs/reproduction.md)")
    a = ap.parse_args()
    text = render(a.template)
    if a.check:
        with open(a.report) as f:
            current = f.read()
        if current != text:
            sys.stdout.writelines(difflib.unified_diff(current.splitlines(True), text.splitlines(True),
                                                       "docs/reproduction.md", "tools/report.py"))
            fail("%s is not what tools/report.py computes from the committed data: run it" % os.path.relpath(a.report, ROOT))
        print("report.py: %s is what the template and the committed data give" % os.path.relpath(a.report, ROOT))
        return
    talus_figures.write_text_atomically(a.report, text)


if __name__ == "__main__":
    main()
