#!/usr/bin/python3
"""The cavity behind the intruder in the first drive period of `wake` runs, as a Markdown table
(claim iii: is the cavity still open when the intruder turns back?).

usage: /usr/bin/python3 tools/wake_table.py [--intruder-diameter D] [--d d] [--rates RESULTS_CSV] LABEL=WAKE_DIR ...

For each run (WAKE_DIR/{summary.json,wake.csv}), in units of the intruder's area pi R^2: the empty
area of the wake region at rest, at t = T/4 (fastest outward stroke), its peak over the outward
stroke (and the phase of the peak), and at the turn (the stroke's last sample, v_x > 0, just before
T/2: the region changes sides when v_x does); then the part of the cavity (empty area above rest)
refilled between the peak and the turn, the peak rms speed of the discs under the intruder over the
period (the cavity base), and the rise after the period. With --rates, a last
column gives each run's initial rise rate from a phase_diagram results.csv (mean over the seeds
finished at that A, f; "-" where none). Needs only the standard library.
"""
import argparse
import csv
import json
import math
import os
import sys


def load(path):
    """summary.json as a dict and wake.csv as {column: [float]} of one wake run directory."""
    with open(os.path.join(path, "summary.json")) as f:
        summary = json.load(f)
    columns = {}
    with open(os.path.join(path, "wake.csv"), newline="") as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                columns.setdefault(k, []).append(float(v))
    return summary, columns


def nearest(times, t):
    return min(range(len(times)), key=lambda k: abs(times[k] - t))


def cavity(summary, c, intruder_area):
    """The first period's cavity figures of one run (areas in units of intruder_area). The outward
    stroke is the samples after t = 0 with v_x > 0: at the turn the wake region changes sides (the
    sample nearest T/2 may already have v_x < 0), so "the turn" is the stroke's last sample."""
    period = 1.0 / summary["frequency"]
    times, vx = c["t"], c["vx"]
    turn = 0
    while turn + 1 < len(times) and vx[turn + 1] > 0:
        turn += 1
    if turn == 0 or turn + 1 == len(times):
        raise ValueError("wake.csv does not hold a whole outward stroke (v_x > 0 from t = 0 to the turn)")
    area = [v / intruder_area for v in c["void_area"]]
    rest = summary["void_fraction_at_rest"] * c["region_area"][0] / intruder_area
    peak = max(range(turn + 1), key=lambda k: area[k])
    opened = area[peak] - rest
    return {
        "amplitude": float(summary["amplitude"]),
        "frequency": float(summary["frequency"]),
        "A_omega": float(summary["A_omega"]),
        "rest": rest,
        "quarter": area[nearest(times, 0.25 * period)],
        "peak": area[peak],
        "peak_phase": times[peak] / period,
        "turn": area[turn],
        "turn_phase": times[turn] / period,
        "refilled": (area[peak] - area[turn]) / opened if opened > 0 else 0.0,
        "base_speed": summary["first_period_peak_base_speed"],
        "rise": summary["rise"],
    }


def sweep_rates(path):
    """{(amplitude, frequency): mean initial rise rate [m/s]} over the finished rows of results.csv."""
    sums = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rate = float(r["initial_rise_rate"])
            if r["status"] == "pending" or not math.isfinite(rate):
                continue
            key = (float(r["amplitude"]), float(r["frequency"]))
            total, n = sums.get(key, (0.0, 0))
            sums[key] = (total + rate, n + 1)
    return {k: total / n for k, (total, n) in sums.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=WAKE_DIR")
    ap.add_argument("--intruder-diameter", type=float, default=0.06, help="D [m] (default 0.06)")
    ap.add_argument("--d", type=float, default=0.01, help="mean bed-disc diameter [m] (default 0.01)")
    ap.add_argument("--rates", help="a phase_diagram results.csv: add each run's initial rise rate")
    args = ap.parse_args()
    if not (args.intruder_diameter > 0 and math.isfinite(args.intruder_diameter)):
        sys.exit(f"wake_table: --intruder-diameter: must be positive, got {args.intruder_diameter}")
    if not (args.d > 0 and math.isfinite(args.d)):
        sys.exit(f"wake_table: --d: must be positive, got {args.d}")
    intruder_area = math.pi * (0.5 * args.intruder_diameter) ** 2
    rates = None
    if args.rates:
        try:
            rates = sweep_rates(args.rates)
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"wake_table: --rates: {args.rates}: {e}")
    rows = []
    for item in args.runs:
        if "=" not in item:
            sys.exit(f"wake_table: '{item}': expected LABEL=WAKE_DIR")
        label, path = item.split("=", 1)
        try:
            r = cavity(*load(path), intruder_area)
        except (OSError, ValueError, KeyError, TypeError, ZeroDivisionError) as e:
            sys.exit(f"wake_table: {path}: missing {e}" if isinstance(e, KeyError) else f"wake_table: {path}: {e}")
        row = (
            f"| {label} | {r['amplitude']:g}, {r['frequency']:g} | {r['A_omega']:.0f} | "
            f"{r['rest']:.2f} | {r['quarter']:.2f} | {r['peak']:.2f} at {r['peak_phase']:.2f} T | {r['turn']:.2f} at {r['turn_phase']:.2f} T | "
            f"{100 * r['refilled']:.0f} % | {r['base_speed']:.2f} | {r['rise'] / args.d:+.2f} |"
        )
        if rates is not None:
            rate = rates.get((r["amplitude"], r["frequency"]))
            row += " - |" if rate is None else f" {rate / args.d:+.2f} |"
        rows.append(row)
    header = ("| run | A [m/s], f [Hz] | A omega [m/s²] | empty area at rest [pi R²] | at T/4 | peak over the stroke | "
              "at the turn (last sample, v_x > 0) | cavity refilled, peak to turn | cavity base speed, peak [m/s] | "
              "rise after 1 period [d] |")
    if rates is not None:
        header += " initial rise rate (sweep) [d/s] |"
    print(header)
    print("|---" * header.count(" |") + "|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
