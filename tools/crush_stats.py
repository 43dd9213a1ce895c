#!/usr/bin/env python3
"""Statistics of crushing series (03_crush_one_particle --seeds N), several runs merged.

Reads the strengths.csv of each RUN_DIR (a series split over several runs, say seeds 1-10 and
11-30, is merged by seed; a seed found twice is an error) and prints one Markdown table row:
seeds, mean cells, mean F/(C_n D), CV, median, min, max, Weibull modulus m, seeds that never
split, unconverged steps / steps, and seconds per test (min-max). The estimators are the
program's (docs/validation.md, "Statistics"): CV with the sample standard deviation, m the
least-squares slope of ln(-ln(1 - P_i)) on ln F_i with P_i = (i - 0.5)/N.

With --against REF_DIR [REF_DIR ...] it also prints, over the seeds both sets share, the mean and
the range of the per-seed ratio F / F_ref and how many seeds are within 1 % (a paired
comparison: the same tessellation under another parameter).
"""
import csv
import math
import os
import statistics
import sys

import cli_common  # tools/cli_common.py, beside this script


def read_series(run_dirs):
    """Rows of every RUN_DIR/strengths.csv, keyed by seed."""
    rows = {}
    for d in run_dirs:
        path = os.path.join(d, "strengths.csv")
        if not os.path.isfile(path):
            sys.exit(f"crush_stats.py: {path}: no such file (run the program with --seeds N, N > 1)")
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                seed = int(r["seed"])
                if seed in rows:
                    sys.exit(f"crush_stats.py: seed {seed} appears twice (second time in {path})")
                rows[seed] = r
    if not rows:
        sys.exit("crush_stats.py: no seeds in " + ", ".join(run_dirs))
    return rows


def weibull_fit(values):
    """Least-squares line of ln(-ln(1 - P_i)) on ln F_i, P_i = (i - 0.5)/N (as the program).

    Returns (m, F0, ln F_i, ln(-ln(1 - P_i))) with the strengths sorted; m and F0 are NaN when
    fewer than two distinct strengths leave the slope undefined."""
    x = sorted(values)
    n = len(x)
    lx = [math.log(v) for v in x]
    ly = [math.log(-math.log(1 - (i + 0.5) / n)) for i in range(n)]
    sx, sy = sum(lx), sum(ly)
    den = n * sum(v * v for v in lx) - sx * sx
    if n < 2 or den <= 0:
        return float("nan"), float("nan"), lx, ly
    m = (n * sum(a * b for a, b in zip(lx, ly)) - sx * sy) / den
    b = (sy - m * sx) / n
    return m, math.exp(-b / m), lx, ly


def summary_row(label, rows):
    s = [float(r["F_over_CnD"]) for r in rows.values()]
    cells = statistics.mean(int(r["cells"]) for r in rows.values())
    cv = statistics.stdev(s) / statistics.mean(s) if len(s) > 1 else float("nan")
    never = sum(float(r["approach_at_split_m"]) < 0 for r in rows.values())
    unconverged = sum(int(r["unconverged_steps"]) for r in rows.values())
    steps = sum(int(r["steps"]) for r in rows.values())
    secs = [float(r["seconds"]) for r in rows.values()]
    return (
        f"| {label} | {len(s)} | {cells:.0f} | {statistics.mean(s):.2f} | {cv:.2f} | "
        f"{statistics.median(s):.2f} | {min(s):.2f} | {max(s):.2f} | {weibull_fit(s)[0]:.2f} | "
        f"{never} | {unconverged} / {steps} | {min(secs):.0f}-{max(secs):.0f} |"
    )


def paired(rows, ref):
    common = sorted(set(rows) & set(ref))
    if not common:
        sys.exit("crush_stats.py: the two sets share no seed")
    ratios = [float(rows[k]["F_over_CnD"]) / float(ref[k]["F_over_CnD"]) for k in common]
    within = sum(abs(q - 1) <= 0.01 for q in ratios)
    return (
        f"paired over seeds {common[0]}-{common[-1]} ({len(common)}): F/F_ref mean {statistics.mean(ratios):.3f}, "
        f"min {min(ratios):.3f}, max {max(ratios):.3f}; {within} of {len(common)} within 1 %"
    )


def main():
    p = cli_common.parser(__doc__, prog="crush_stats.py")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", type=cli_common.existing_dir,
                   help="folders 03_crush_one_particle wrote with --seeds N")
    p.add_argument("--label", default=None, help="first column of the row (default: the first RUN_DIR)")
    p.add_argument("--against", nargs="+", metavar="REF_DIR", type=cli_common.existing_dir, default=None,
                   help="reference series for a seed-by-seed comparison")
    a = p.parse_args()
    rows = read_series(a.run_dirs)
    print("| series | seeds | mean cells | mean F/(C_n D) | CV | median | min | max | Weibull m | never split "
          "| unconverged steps | s per test |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    print(summary_row(a.label or a.run_dirs[0], rows))
    if a.against:
        print(paired(rows, read_series(a.against)))


if __name__ == "__main__":
    main()
