#!/usr/bin/env python3
"""Figures of the example programs that have no plot script of their own.

EXAMPLE (the program that wrote RUN_DIR) and what is drawn, in RUN_DIR/EXAMPLE.png by default:
  01_drop                height of the square's lowest side against time (trajectory.csv), the
                         first four apexes marked with their ratio to the previous one
  02_incline             measured and expected acceleration against the slope (incline.csv)
  04_ball_mill           the final cells coloured by their particle's damage, balls grey
                         (cells.csv), and S/S0, <d>/<d0> against revolutions (timeseries.csv)
  06_custom_restitution  measured e over e_n per bounce for both rules (bounces.csv), and the
                         energy of the column of squares over time (column.csv)
  07_custom_sweep        sweeps per step against time, a 50-step running mean per order
                         (sweeps.csv)
The other examples have their own scripts: plot_crushing.py (03), plot_custom_law.py (05),
plot_drum_flow.py (08).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402

import cli_common  # noqa: E402  (tools/cli_common.py, beside this script)

# Intact green to fully broken black, as tools/plot_mill.py.
DAMAGE = LinearSegmentedColormap.from_list("damage", ["#2ca02c", "#d4d400", "#d62728", "#000000"])


def read_rows(path):
    """Rows of a CSV file as dicts; '#' lines are comments (their key=value pairs are returned too)."""
    meta = {}
    lines = []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("#"):
                for word in line[1:].split():
                    if "=" in word:
                        key, value = word.split("=", 1)
                        meta[key] = value
            else:
                lines.append(line)
    return list(csv.DictReader(lines)), meta


def column(rows, key):
    return [float(r[key]) for r in rows]


def plot_drop(run_dir):
    rows, _ = read_rows(os.path.join(run_dir, "trajectory.csv"))
    side = 0.01  # the program's square
    t = column(rows, "time")
    y = [v - 0.5 * side for v in column(rows, "y")]
    vy = column(rows, "vy")
    fig, ax = plt.subplots(figsize=(7, 3.8))
    ax.plot(t, [v * 1e3 for v in y], lw=1)
    previous = y[0]
    apexes = 0
    for k in range(1, len(rows)):
        if vy[k - 1] > 0 >= vy[k] and apexes < 4:  # apex (sampled every 10 steps); later ones are tiny
            apexes += 1
            ax.plot(t[k], y[k] * 1e3, "o", color="C3", ms=4)
            ax.annotate(f"x{y[k] / previous:.3f}", (t[k], y[k] * 1e3), textcoords="offset points",
                        xytext=(4, 4), fontsize=8)
            previous = y[k]
    ax.set_xlim(0, 0.5)  # at rest after about 0.35 s
    ax.set_xlabel("time (s)")
    ax.set_ylabel("height of the lowest side (mm)")
    ax.set_title("square dropped from 5 cm, e_n = 0.5: each apex is e_n^2 = 0.25 of the previous",
                 fontsize=9)
    ax.grid(alpha=0.3)
    return fig


def plot_incline(run_dir):
    rows, _ = read_rows(os.path.join(run_dir, "incline.csv"))
    slope = column(rows, "slope_degrees")
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ax.plot(slope, column(rows, "expected_acceleration"), "-", color="k", lw=1,
            label="g (sin theta - mu cos theta), 0 below atan(mu)")
    ax.plot(slope, column(rows, "measured_acceleration"), "o", color="C3", label="simulated")
    ax.axvline(math.degrees(math.atan(0.4)), color="C0", ls="--", lw=0.8, label="atan(0.4) = 21.8 deg")
    ax.set_xlabel("slope (degrees)")
    ax.set_ylabel("acceleration down the slope (m/s^2)")
    ax.set_title("block on an incline, mu = 0.4", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_ball_mill(run_dir):
    cells, meta = read_rows(os.path.join(run_dir, "cells.csv"))
    series, _ = read_rows(os.path.join(run_dir, "timeseries.csv"))
    polygons, kind, damage = {}, {}, {}
    for r in cells:
        b = int(r["body"])
        polygons.setdefault(b, []).append((float(r["x"]) * 1e3, float(r["y"]) * 1e3))
        kind[b] = r["kind"]
        damage[b] = float(r["damage"])
    bodies = sorted(polygons)
    fig, (ax_m, ax_s) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1, 1.3]})
    radius = 0.5 * float(meta.get("drum_diameter", "0")) * 1e3
    if radius > 0:
        ax_m.add_patch(plt.Circle((0, 0), radius, fill=False, color="k", lw=1))
    balls = [b for b in bodies if kind[b] == "ball"]
    cell_ids = [b for b in bodies if kind[b] != "ball"]
    ax_m.add_collection(PolyCollection([polygons[b] for b in balls], facecolors="0.6", edgecolors="k",
                                       linewidths=0.5))
    coll = PolyCollection([polygons[b] for b in cell_ids], array=[damage[b] for b in cell_ids], cmap=DAMAGE,
                          edgecolors="k", linewidths=0.2)
    coll.set_clim(0, max(0.1, max((damage[b] for b in cell_ids), default=0)))
    ax_m.add_collection(coll)
    fig.colorbar(coll, ax=ax_m, label="damage of the particle", shrink=0.8)
    ax_m.set_xlim(-radius * 1.05, radius * 1.05)
    ax_m.set_ylim(-radius * 1.05, radius * 1.05)
    ax_m.set_aspect("equal")
    ax_m.set_xlabel("x (mm)")
    ax_m.set_ylabel("y (mm)")
    last = series[-1]
    ax_m.set_title(f"after {float(last['revolutions']):.2f} revolutions: {len(cell_ids)} cells, "
                   f"{int(last['fragments'])} fragments", fontsize=9)
    rev = column(series, "revolutions")
    ax_s.plot(rev, column(series, "specific_surface_ratio"), label="S / S0")
    ax_s.plot(rev, column(series, "mean_size_ratio"), ls="--", label="<d> / <d0> (number mean)")
    ax_s.plot(rev, column(series, "mean_size_ratio_area_weighted"), label="<d>_A / <d0>_A (area-weighted)")
    ax_s.set_xlabel("revolutions")
    ax_s.set_ylabel("ratio to the initial sample")
    ax_b = ax_s.twinx()
    ax_b.plot(rev, column(series, "broken_points"), color="0.5", ls=":", label="broken points")
    ax_b.set_ylabel("broken bonded points")
    lines = ax_s.get_legend_handles_labels()
    more = ax_b.get_legend_handles_labels()
    ax_s.legend(lines[0] + more[0], lines[1] + more[1], fontsize=8, loc="center left")
    ax_s.grid(alpha=0.3)
    ax_s.set_title("sample measures against revolutions", fontsize=9)
    fig.tight_layout()
    return fig


def plot_restitution(run_dir):
    bounces, _ = read_rows(os.path.join(run_dir, "bounces.csv"))
    energy, _ = read_rows(os.path.join(run_dir, "column.csv"))
    fig, (ax_e, ax_c) = plt.subplots(1, 2, figsize=(11, 4))
    ax_e.axhline(1, color="k", lw=0.8)
    styles = {"weighted_mean": dict(marker="o", mfc="none", ms=8, ls="-", lw=0.8),
              "impact_newton": dict(marker="x", ms=6, ls="none")}
    for k, e_n in enumerate(sorted({float(r["e_n"]) for r in bounces})):
        for rule, style in styles.items():
            rows = [r for r in bounces if r["rule"] == rule and float(r["e_n"]) == e_n]
            ax_e.plot(column(rows, "bounce"), [v / e_n for v in column(rows, "measured_e")], color=f"C{k}",
                      label=f"{rule}, e_n = {e_n:g}", **style)
    ax_e.set_xticks([1, 2, 3, 4])
    ax_e.set_xlabel("bounce k")
    ax_e.set_ylabel("measured e / e_n, e = sqrt(apex_k / apex_(k-1))")
    ax_e.set_title("square dropped from 5 cm (bounce 4 at e_n = 0.3 is 3 micrometres high)", fontsize=9)
    ax_e.grid(alpha=0.3)
    ax_e.legend(fontsize=7)
    for k, (rule, ls) in enumerate((("weighted_mean", "-"), ("impact_newton", "--"))):
        for e_n in sorted({float(r["e_n"]) for r in energy}):
            rows = [r for r in energy if r["rule"] == rule and float(r["e_n"]) == e_n]
            ax_c.plot(column(rows, "time"), column(rows, "energy_ratio"), ls=ls, lw=1.2 - 0.5 * k,
                      color="C0" if e_n < 1 else "C3", label=f"{rule}, e_n = {e_n:g}")
    ax_c.set_xlabel("time (s)")
    ax_c.set_ylabel("energy / initial energy")
    ax_c.set_title("column of 4 squares dropped from 5 cm", fontsize=9)
    ax_c.grid(alpha=0.3)
    ax_c.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_sweep(run_dir):
    rows, _ = read_rows(os.path.join(run_dir, "sweeps.csv"))
    orders = []
    for r in rows:
        if r["order"] not in orders:
            orders.append(r["order"])
    window = 50
    fig, ax = plt.subplots(figsize=(7, 4))
    for order in orders:
        mine = [r for r in rows if r["order"] == order]
        t = column(mine, "time")
        s = column(mine, "sweeps")
        mean = [sum(s[max(0, k - window + 1):k + 1]) / (k + 1 - max(0, k - window + 1)) for k in range(len(s))]
        capped = sum(1 for r in mine if r["converged"] == "0")
        ax.plot(t, mean, lw=1.2, label=f"{order}: {sum(s) / len(s):.1f} per step, {capped} capped")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"NLGS sweeps per step ({window}-step running mean)")
    ax.set_title("150 pentagons in the 0.15 m drum at 50 rpm, cap 200 sweeps", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


PLOTS = {
    "01_drop": plot_drop,
    "02_incline": plot_incline,
    "04_ball_mill": plot_ball_mill,
    "06_custom_restitution": plot_restitution,
    "07_custom_sweep": plot_sweep,
}


def main(argv):
    p = cli_common.parser(__doc__, prog="plot_examples.py")
    p.add_argument("example", metavar="EXAMPLE", choices=sorted(PLOTS), help="the program that wrote RUN_DIR")
    cli_common.add_run_dir(p, "the folder it wrote")
    cli_common.add_figure_options(p, output=True)
    args = p.parse_args(argv)
    fig = PLOTS[args.example](args.run_dir)
    path = args.output or os.path.join(args.run_dir, args.example + ".png")
    fig.savefig(path, dpi=args.dpi, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv[1:])
