#!/usr/bin/env python3
"""Figures of a 03_crush_one_particle run.

Writes in RUN_DIR:
  force_curve.png  F/(C_n D) against approach/D (first seed), the peak and the first split marked
  fragments.png    the final cells coloured by fragment
  strengths.png    if strengths.csv exists: histogram of F/(C_n D) and the Weibull plot
                   ln(-ln(1 - P)) against ln F, with the fitted modulus m (also printed)
C_n and D are read from RUN_DIR/summary.json.
"""
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

import cli_common  # noqa: E402  (tools/cli_common.py, beside this script)
from crush_stats import weibull_fit  # noqa: E402  (the estimator of tools/crush_stats.py)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(run_dir, dpi):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    spec = summary["spec"]
    c_n, diameter = spec["c_n_Pa"], spec["diameter_m"]
    scale = c_n * diameter
    label = (
        f"{spec['sides']}-gon D = {diameter * 1e3:g} mm, d_cell = {spec['d_cell_m'] * 1e3:g} mm, "
        f"alpha = {spec['alpha']:g}, mu = {spec['mu']:g}, platen mu = {spec['platen_mu']:g}"
    )
    if spec.get("envelope", "mohr_coulomb") != "mohr_coulomb":
        label += f", {spec['envelope']} envelope"
    written = []

    # (a) force curve of the first seed
    curve = read_rows(os.path.join(run_dir, "force_curve.csv"))
    approach = [float(r["approach_m"]) / diameter for r in curve]
    force = [float(r["force_N_per_m"]) / scale for r in curve]
    first = summary["first_seed"]
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ax.plot(approach, force, lw=1, label="mean of the two platens")
    ax.plot(first["approach_at_peak_over_D"], first["F_over_CnD"], "o", color="C3",
            label=f"strength F/(C_n D) = {first['F_over_CnD']:.3g}")
    if first["approach_at_split_m"] is not None:
        ax.axvline(first["approach_at_split_m"] / diameter, color="k", ls="--", lw=0.8, label="first split")
    ax.set_xlabel("platen approach / D")
    ax.set_ylabel("F / (C_n D)")
    ax.set_title(f"seed {first['seed']}: {label}", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    path = os.path.join(run_dir, "force_curve.png")
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    written.append(path)

    # (b) final cells coloured by fragment
    polys = {}
    fragment_of = {}
    for r in read_rows(os.path.join(run_dir, "cells.csv")):
        c = int(r["cell"])
        polys.setdefault(c, []).append((float(r["x_m"]) * 1e3, float(r["y_m"]) * 1e3))
        fragment_of[c] = int(r["fragment"])
    fragments = sorted(set(fragment_of.values()))
    index = {f: k for k, f in enumerate(fragments)}
    cmap = plt.get_cmap("tab10" if len(fragments) <= 10 else "tab20")
    cells = sorted(polys)
    fig, ax = plt.subplots(figsize=(5, 5))
    coll = PolyCollection([polys[c] for c in cells],
                          facecolors=[cmap(index[fragment_of[c]] % cmap.N) for c in cells],
                          edgecolors="k", linewidths=0.5)
    ax.add_collection(coll)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"seed {first['seed']}: {len(cells)} cells, {len(fragments)} fragments at the end", fontsize=9)
    path = os.path.join(run_dir, "fragments.png")
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    written.append(path)

    # (c) strengths over seeds
    strengths_path = os.path.join(run_dir, "strengths.csv")
    if os.path.exists(strengths_path):
        rows = read_rows(strengths_path)
        s = [float(r["F_over_CnD"]) for r in rows]
        n = len(s)
        mean = sum(s) / n
        sd = math.sqrt(sum((v - mean) ** 2 for v in s) / (n - 1)) if n > 1 else 0.0
        fig, (h, w) = plt.subplots(1, 2, figsize=(9, 3.6))
        h.hist(s, bins=max(5, min(15, n // 3)), color="C0", edgecolor="k")
        h.set_xlabel("F / (C_n D)")
        h.set_ylabel("seeds")
        h.set_title(f"{n} seeds: mean {mean:.3g}, CV {sd / mean if mean else 0:.2f}", fontsize=9)
        if n >= 3 and min(s) > 0:
            m, f0, lx, ly = weibull_fit(s)
            w.plot(lx, ly, "o", ms=4, label="seeds")
            xs = [min(lx), max(lx)]
            w.plot(xs, [m * (x - math.log(f0)) for x in xs], "-", color="C3",
                   label=f"fit: m = {m:.2f}, F0/(C_n D) = {f0:.3g}")
            w.legend(fontsize=8)
            print(f"{run_dir}: {n} seeds, F/(C_n D) mean {mean:.4g}, CV {sd / mean:.3f}, "
                  f"Weibull modulus m = {m:.2f}, scale {f0:.4g}")
        w.set_xlabel("ln(F / (C_n D))")
        w.set_ylabel("ln(-ln(1 - P))")
        w.set_title("Weibull plot, P_i = (i - 0.5)/N", fontsize=9)
        w.grid(alpha=0.3)
        fig.suptitle(label, fontsize=8)
        path = os.path.join(run_dir, "strengths.png")
        fig.savefig(path, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
        written.append(path)
    print("wrote " + ", ".join(written))


if __name__ == "__main__":
    parser = cli_common.parser(__doc__, prog="plot_crushing.py")
    cli_common.add_run_dir(parser, "the folder 03_crush_one_particle wrote")
    cli_common.add_figure_options(parser)
    args = parser.parse_args()
    main(args.run_dir, args.dpi)
