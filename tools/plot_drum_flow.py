#!/usr/bin/env python3
"""Figures of a 03_drum_flow run: the last snapshot of the drum and the dynamic angle over time.

Usage: plot_drum_flow.py RUN_DIR   (writes RUN_DIR/snapshot.png and RUN_DIR/angle.png)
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


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(run_dir):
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
    fig, ax = plt.subplots(figsize=(6, 6))
    coll = PolyCollection(polys, array=colours, cmap="viridis", edgecolors="k", linewidths=0.2)
    ax.add_collection(coll)
    fig.colorbar(coll, ax=ax, label="speed (m/s)", shrink=0.8)
    ax.add_patch(plt.Circle((0, 0), 0.075, fill=False, color="k", linewidth=1.5))
    ax.set_xlim(-0.08, 0.08)
    ax.set_ylim(-0.08, 0.08)
    ax.set_aspect("equal")
    ax.set_title(f"drum at the last snapshot ({os.path.basename(snapshots[-1])})")
    fig.savefig(os.path.join(run_dir, "snapshot.png"), dpi=150, bbox_inches="tight")

    series = read_rows(os.path.join(run_dir, "timeseries.csv"))
    rev = [float(r["revolutions"]) for r in series]
    angle = [float(r["dynamic_angle_degrees"]) for r in series]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(rev, angle)
    ax.set_xlabel("drum revolutions")
    ax.set_ylabel("free-surface angle (degrees)")
    ax.grid(alpha=0.3)
    fig.savefig(os.path.join(run_dir, "angle.png"), dpi=150, bbox_inches="tight")
    print(f"wrote {run_dir}/snapshot.png and {run_dir}/angle.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
