#!/usr/bin/env python3
"""Figures of a 08_drum_flow run: the last snapshot of the drum and the dynamic angle over time.

Writes RUN_DIR/snapshot.png, RUN_DIR/angle.png and RUN_DIR/drum_flow.png (the two side by side).
"""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

import cli_common  # noqa: E402  (tools/cli_common.py, beside this script)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def draw_snapshot(fig, ax, run_dir):
    shapes = {}
    kinds = {}
    for row in read_rows(os.path.join(run_dir, "shapes.csv")):
        shapes.setdefault(int(row["body"]), []).append((float(row["x"]), float(row["y"])))
        kinds[int(row["body"])] = row["kind"]
    snapshots = sorted(glob.glob(os.path.join(run_dir, "bodies_*.csv")))
    if not snapshots:
        sys.exit(f"plot_drum_flow: no bodies_*.csv snapshot in {run_dir}")
    polys, colours = [], []
    for row in read_rows(snapshots[-1]):
        b = int(row["body"])
        x, y, a = float(row["x"]), float(row["y"]), float(row["angle"])
        c, s = math.cos(a), math.sin(a)
        polys.append([(x + c * px - s * py, y + s * px + c * py) for px, py in shapes[b]])
        speed = math.hypot(float(row["vx"]), float(row["vy"]))
        colours.append(speed)
    coll = PolyCollection(polys, array=colours, cmap="viridis", edgecolors="k", linewidths=0.2)
    ax.add_collection(coll)
    fig.colorbar(coll, ax=ax, label="speed (m/s)", shrink=0.8)
    ax.add_patch(plt.Circle((0, 0), 0.075, fill=False, color="k", linewidth=1.5))
    ax.set_xlim(-0.08, 0.08)
    ax.set_ylim(-0.08, 0.08)
    ax.set_aspect("equal")
    ax.set_title(f"drum at the last snapshot ({os.path.basename(snapshots[-1])})")


def draw_angle(ax, run_dir):
    series = read_rows(os.path.join(run_dir, "timeseries.csv"))
    rev = [float(r["revolutions"]) for r in series]
    angle = [float(r["dynamic_angle_degrees"]) for r in series]
    ax.plot(rev, angle)
    ax.set_xlabel("drum revolutions")
    ax.set_ylabel("free-surface angle (degrees)")
    ax.grid(alpha=0.3)


def main(run_dir):
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_snapshot(fig, ax, run_dir)
    fig.savefig(os.path.join(run_dir, "snapshot.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 3.5))
    draw_angle(ax, run_dir)
    fig.savefig(os.path.join(run_dir, "angle.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)

    fig, (ax_s, ax_a) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1, 1.2]})
    draw_snapshot(fig, ax_s, run_dir)
    draw_angle(ax_a, run_dir)
    ax_a.set_title("free-surface angle (major axis of the bed)")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "drum_flow.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {run_dir}/snapshot.png, {run_dir}/angle.png and {run_dir}/drum_flow.png (both side by side)")


if __name__ == "__main__":
    parser = cli_common.parser(__doc__, prog="plot_drum_flow.py")
    cli_common.add_run_dir(parser, "the folder 08_drum_flow wrote")
    main(parser.parse_args().run_dir)
