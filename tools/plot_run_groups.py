#!/usr/bin/env python3
"""Draws groups of cdbcm-mill runs against revolutions: the mean of each group's seeds and the band
of one seed-to-seed standard deviation around it, for <d>/<d0>, S/S0 and the broken points (the
paper's Figs. 6 and 8 for any comparison: time steps, solvers, ball sizes).

    plot_run_groups.py --group 'h = 5e-6 s=runs/h5e-6_seed*' --group 'h = 1e-5 s=runs/h1e-5_seed*' \\
        --output time_step_study.png

Each run folder's timeseries.csv is read; the runs of a group are put on the revolutions of its
shortest run (the samples are at the same simulated times when the runs share the drum and the
output settings).
"""
import csv
import os
import sys

import cli_common  # tools/cli_common.py, beside this script

PANELS = [("mean_size_ratio", "<d>/<d0>"), ("specific_surface_ratio", "S/S0"), ("broken_points", "broken points")]


def read_series(folder):
    path = os.path.join(folder, "timeseries.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_run_groups: {path}: {e}")
    if not rows:
        sys.exit(f"plot_run_groups: {path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in ["revolutions"] + [p[0] for p in PANELS]}


def main():
    ap = cli_common.parser(__doc__)
    cli_common.add_group_option(ap)
    ap.add_argument("--output", required=True, help="the PNG to write")
    ap.add_argument("--dpi", type=cli_common.positive_int, default=120)
    args = ap.parse_args()
    groups = []
    for label, folders in cli_common.run_groups(ap, args.group):
        groups.append((label, [read_series(f) for f in folders]))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, len(PANELS), figsize=(4.2 * len(PANELS), 3.6))
    for label, runs in groups:
        n = min(len(r["revolutions"]) for r in runs)
        rev = np.array(runs[0]["revolutions"][:n])
        for ax, (key, name) in zip(axes, PANELS):
            values = np.array([r[key][:n] for r in runs])
            mean = values.mean(axis=0)
            std = values.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros(n)
            line, = ax.plot(rev, mean, label=f"{label} ({len(runs)} runs)")
            ax.fill_between(rev, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
            ax.set_xlabel("revolutions")
            ax.set_ylabel(name)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=args.dpi)
    print(f"plot_run_groups: wrote {args.output}")


if __name__ == "__main__":
    main()
