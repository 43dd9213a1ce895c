#!/usr/bin/env python3
"""Figures of cdbcm-mill runs (the paper's Figs. 4-10).

Usage: plot_mill.py [--out DIR] RUN_DIR [RUN_DIR ...]

Writes, in --out (default: the first run folder):
  size_and_surface.png  <d>/<d0> (number and area-weighted) and S/S0 against revolutions, every
                        run overlaid (Figs. 6 and 8)
and in each run folder:
  breakage_map.png      positions of the breakage events in the laboratory frame centred on the
                        drum, coloured by revolution, tension and shear marked apart (Figs. 7, 10)
  snapshot.png          the last VTK frame: cells coloured by their parent's damage from intact
                        green to black, balls grey, force chains as lines whose width is
                        proportional to the normal force (Figs. 4, 5 and 9)
"""
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import cli_common  # tools/cli_common.py, beside this script

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402

DAMAGE = LinearSegmentedColormap.from_list("damage", ["#2ca02c", "#d4d400", "#d62728", "#000000"])


def read_csv(path):
    with open(path, newline="") as f:
        return [row for row in csv.DictReader(f)]


def label_of(run_dir):
    """The run folder's name (sweeps name folders after their cases), else the preset."""
    name = os.path.basename(os.path.normpath(run_dir))
    if name:
        return name
    with open(os.path.join(run_dir, "manifest.json")) as f:
        return json.load(f).get("preset", run_dir)


def drum_radius(run_dir):
    with open(os.path.join(run_dir, "manifest.json")) as f:
        return 0.5 * json.load(f)["config"]["drum"]["diameter"]


def plot_series(run_dirs, out_dir):
    fig, (ax_d, ax_s) = plt.subplots(1, 2, figsize=(10, 4))
    for run in run_dirs:
        rows = read_csv(os.path.join(run, "timeseries.csv"))
        if not rows:
            continue
        rev = [float(r["revolutions"]) for r in rows]
        line, = ax_d.plot(rev, [float(r["mean_size_ratio"]) for r in rows], label=label_of(run))
        ax_d.plot(rev, [float(r["mean_size_ratio_area_weighted"]) for r in rows], ls="--", color=line.get_color())
        ax_s.plot(rev, [float(r["specific_surface_ratio"]) for r in rows], color=line.get_color(), label=label_of(run))
    ax_d.set_xlabel("revolutions")
    ax_d.set_ylabel(r"$\langle d\rangle/\langle d_0\rangle$  (solid: number mean, dashed: area-weighted)")
    ax_s.set_xlabel("revolutions")
    ax_s.set_ylabel(r"$S/S_0$")
    ax_d.legend(fontsize=8)
    for ax in (ax_d, ax_s):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, "size_and_surface.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def laboratory_position(event):
    """A breakage_events.csv row's position in the laboratory frame centred on the drum (m).

    The CSV holds positions in the frame turning with the drum; the paper's maps are in the
    laboratory frame (where the charge cascades), so turn them back by the drum's angle at the
    event, 2 pi revolutions."""
    a = 2 * math.pi * float(event["revolution"])
    x, y = float(event["x_drum"]), float(event["y_drum"])
    return math.cos(a) * x - math.sin(a) * y, math.sin(a) * x + math.cos(a) * y


def plot_events(run_dir):
    rows = read_csv(os.path.join(run_dir, "breakage_events.csv"))
    radius = drum_radius(run_dir)
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.add_patch(plt.Circle((0, 0), radius, fill=False, color="k", lw=1))
    for mode, marker in (("tension", "o"), ("shear", "^")):
        sel = [r for r in rows if r["mode"] == mode]
        if sel:
            pts = [laboratory_position(r) for r in sel]
            sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts],
                            c=[float(r["revolution"]) for r in sel], s=4, marker=marker, cmap="viridis",
                            label=f"{mode} ({len(sel)})")
    if rows:
        fig.colorbar(sc, ax=ax, label="revolution")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * radius, 1.05 * radius)
    ax.set_ylim(-1.05 * radius, 1.05 * radius)
    ax.set_title(f"breakage events, laboratory frame ({len(rows)} points)")
    fig.tight_layout()
    path = os.path.join(run_dir, "breakage_map.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def read_vtp(path):
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    pts = [float(v) for v in piece.find("Points/DataArray").text.split()]
    xy = list(zip(pts[0::3], pts[1::3]))
    data = {a.get("Name"): [float(v) for v in (a.text or "").split()] for a in piece.findall("CellData/DataArray")}
    cells = []
    for tag in ("Polys", "Lines"):
        block = piece.find(tag)
        if block is None:
            continue
        arrays = {a.get("Name"): [int(v) for v in (a.text or "").split()] for a in block.findall("DataArray")}
        start = 0
        for end in arrays.get("offsets", []):
            cells.append([xy[i] for i in arrays["connectivity"][start:end]])
            start = end
    return cells, data


def plot_snapshot(run_dir):
    pvd = os.path.join(run_dir, "run.pvd")
    if not os.path.exists(pvd):
        return None
    sets = [(float(d.get("timestep")), d.get("part"), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]
    if not sets:
        return None
    last = max(t for t, _, _ in sets)
    files = {part: f for t, part, f in sets if t == last}
    cells, data = read_vtp(os.path.join(run_dir, files["0"]))
    radius = drum_radius(run_dir)
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.add_patch(plt.Circle((0, 0), radius, fill=False, color="k", lw=1))
    kind = data["kind"]
    powder = [c for c, k in zip(cells, kind) if k == 0]
    damage = [d for d, k in zip(data["damage"], kind) if k == 0]
    ax.add_collection(PolyCollection(powder, array=damage, cmap=DAMAGE, clim=(0, 1), edgecolors="#00000030",
                                     linewidths=0.2))
    ax.add_collection(PolyCollection([c for c, k in zip(cells, kind) if k == 1], facecolors="#b0b0b0",
                                     edgecolors="#606060", linewidths=0.5))
    if "1" in files:
        lines, ldata = read_vtp(os.path.join(run_dir, files["1"]))
        # Force chains between particles and against the wall; the bonds inside a particle are not drawn.
        keep = [k for k, src in enumerate(ldata.get("source", [])) if src != 3]
        lines = [lines[k] for k in keep]
        impulse = [ldata["normal_impulse"][k] for k in keep]
        if impulse:
            top = max(impulse)
            ax.add_collection(LineCollection(lines, linewidths=[3.0 * r / top for r in impulse], colors="#1f3fbf"))
    sm = plt.cm.ScalarMappable(cmap=DAMAGE, norm=plt.Normalize(0, 1))
    fig.colorbar(sm, ax=ax, label="damage of the parent particle", shrink=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(-1.02 * radius, 1.02 * radius)
    ax.set_ylim(-1.02 * radius, 1.02 * radius)
    ax.set_title(f"t = {last:.3f} s; force chains: width ~ normal force")
    fig.tight_layout()
    path = os.path.join(run_dir, "snapshot.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    parser = cli_common.parser(__doc__)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--out")
    args = parser.parse_args()
    for run in args.runs:
        if not os.path.exists(os.path.join(run, "timeseries.csv")):
            sys.exit(f"plot_mill: {run} has no timeseries.csv (not a cdbcm-mill run folder)")
    written = [plot_series(args.runs, args.out or args.runs[0])]
    for run in args.runs:
        written.append(plot_events(run))
        snap = plot_snapshot(run)
        if snap:
            written.append(snap)
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
