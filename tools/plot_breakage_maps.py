#!/usr/bin/env python3
"""Breakage maps of groups of cdbcm-mill runs side by side (the paper's Fig. 10): for each group,
where its broken points broke, in the laboratory frame centred on the drum, pooled over the
group's seeds.

    plot_breakage_maps.py --group 'N_b = 2=runs/trends/ball_number_2_seed*' \\
        --group 'N_b = 8=runs/trends/ball_number_8_seed*' --output maps.png

Each panel is a density: broken points per run per mm² on a hexagonal grid of --gridsize cells
across the drum, on one logarithmic colour scale shared by the panels, so that the panels compare
both where and how much each case breaks. The drum turns counter-clockwise (a positive drum.rpm),
so the charge rises on the right and cascades down to the left. The groups' runs must share the
drum's diameter (read from each run's manifest.json).
"""
import os
import sys

import cli_common  # tools/cli_common.py, beside this script
import plot_mill  # tools/plot_mill.py: the CSV reader and the laboratory frame


def main():
    ap = cli_common.parser(__doc__)
    cli_common.add_group_option(ap)
    ap.add_argument("--output", required=True, help="the PNG to write")
    ap.add_argument("--gridsize", type=cli_common.positive_int, default=24, help="hexagons across the drum")
    ap.add_argument("--dpi", type=cli_common.positive_int, default=120)
    args = ap.parse_args()
    groups, radius = [], None
    for label, folders in cli_common.run_groups(ap, args.group):
        points = []
        for folder in folders:
            r = plot_mill.drum_radius(folder)
            if radius is None:
                radius = r
            elif abs(r - radius) > 1e-12:
                sys.exit(f"plot_breakage_maps: {folder}: drum diameter {2 * r} m differs from the first run's "
                         f"{2 * radius} m")
            try:
                events = plot_mill.read_csv(os.path.join(folder, "breakage_events.csv"))
            except OSError as e:
                sys.exit(f"plot_breakage_maps: {e}")
            points += [plot_mill.laboratory_position(e) for e in events]
        groups.append((label, len(folders), points))

    import matplotlib.pyplot as plt  # plot_mill selected the Agg backend
    from matplotlib.colors import LogNorm
    import numpy as np

    n = len(groups)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n + 0.8, 3.6), squeeze=False)
    axes = axes[0]
    # A hexagon of width 2 radius / gridsize holds (sqrt(3)/2) (2 radius / gridsize)^2 of area.
    hex_area_mm2 = (3 ** 0.5 / 2) * (2e3 * radius / args.gridsize) ** 2
    densities = []
    for ax, (label, runs, points) in zip(axes, groups):
        xy = np.array(points) if points else np.zeros((0, 2))
        weights = np.full(len(xy), 1.0 / (runs * hex_area_mm2))
        hb = ax.hexbin(xy[:, 0], xy[:, 1], C=weights, reduce_C_function=np.sum, gridsize=args.gridsize,
                       extent=(-radius, radius, -radius, radius), mincnt=1, cmap="inferno_r")
        densities.append(hb)
        ax.add_patch(plt.Circle((0, 0), radius, fill=False, color="k", lw=1))
        ax.set_aspect("equal")
        ax.set_xlim(-1.05 * radius, 1.05 * radius)
        ax.set_ylim(-1.05 * radius, 1.05 * radius)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{label}\n{len(points) / runs:.0f} points per run ({runs} runs)", fontsize=9)
    values = np.concatenate([hb.get_array() for hb in densities if len(hb.get_array())] or [np.ones(1)])
    positive = values[values > 0]
    norm = LogNorm(vmin=positive.min() if len(positive) else 1e-3, vmax=positive.max() if len(positive) else 1.0)
    for hb in densities:
        hb.set_norm(norm)
    fig.colorbar(densities[-1], ax=list(axes), label="broken points per run per mm²", shrink=0.85)
    fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    print(f"plot_breakage_maps: wrote {args.output}")


if __name__ == "__main__":
    main()
