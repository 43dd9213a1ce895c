#!/usr/bin/env python3
"""Checks a cdbcm-mill run folder against docs/mill.md (used by the test suite).

Exits non-zero with a message naming the first problem found.
"""
import csv
import json
import math
import os
import sys

import cli_common  # tools/cli_common.py, beside this script

COLUMNS = ["time", "revolutions", "mean_size_ratio", "mean_size_ratio_area_weighted", "specific_surface_ratio",
           "fragments", "broken_bonds", "broken_points", "mean_damage", "kinetic_energy",
           "dissipated_ball_ball", "dissipated_ball_powder", "dissipated_powder_powder", "dissipated_wall_ball",
           "dissipated_wall_powder", "dissipated_bond_breakage", "drum_work", "iterations_mean",
           "iterations_max", "unconverged_steps", "residual", "contacts", "locked_fragments", "unlocks"]
EVENT_COLUMNS = ["time", "revolution", "x_drum", "y_drum", "parent", "cell_i", "cell_j", "mode"]
REPORT_KEYS = ["particles", "cells", "bonds", "balls", "powder_area", "ball_area", "ball_to_powder_ratio",
               "filling_degree", "froude_number", "d0_number_mean", "d0_area_weighted", "drum_to_ball_diameter",
               "ball_to_d0", "table2_vb_vp_column", "table2_U"]


def fail(msg):
    sys.exit(f"check_mill_run: {msg}")


def main(run, revolutions, samples):
    with open(os.path.join(run, "manifest.json")) as f:
        manifest = json.load(f)
    for key in ("config", "builder_report", "policies", "version", "preset", "build"):
        if key not in manifest:
            fail(f"manifest.json lacks '{key}'")
    for key in REPORT_KEYS:
        if key not in manifest["builder_report"]:
            fail(f"builder report lacks '{key}'")
    with open(os.path.join(run, "timeseries.csv"), newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [r for r in reader]
    if header != COLUMNS:
        fail(f"timeseries.csv columns {header} differ from the documented {COLUMNS}")
    if len(rows) != samples + 1:
        fail(f"timeseries.csv has {len(rows)} rows, expected {samples + 1} (t = 0 and {samples} samples)")
    for r in rows:
        if len(r) != len(COLUMNS) or not all(math.isfinite(float(x)) for x in r):
            fail(f"bad timeseries row {r}")
    last_rev = float(rows[-1][1])
    if abs(last_rev - revolutions) > 1e-3 * max(revolutions, 1):
        fail(f"last row at {last_rev} revolutions, expected {revolutions}")
    times = [float(r[0]) for r in rows]
    if any(b <= a for a, b in zip(times, times[1:])):
        fail("timeseries times are not increasing")
    sizes = [float(r[2]) for r in rows]
    surfaces = [float(r[4]) for r in rows]
    if any(s < 1 - 1e-12 for s in surfaces) or any(b < a - 1e-12 for a, b in zip(surfaces, surfaces[1:])):
        fail("S/S0 must start at 1 and never decrease (fragmentation is irreversible)")
    if abs(sizes[0] - 1) > 1e-12:
        fail(f"<d>/<d0> starts at {sizes[0]}, not 1")
    with open(os.path.join(run, "breakage_events.csv"), newline="") as f:
        reader = csv.reader(f)
        if next(reader) != EVENT_COLUMNS:
            fail("breakage_events.csv columns differ from the documented ones")
        for r in reader:
            if len(r) != len(EVENT_COLUMNS) or r[-1] not in ("tension", "shear"):
                fail(f"bad event row {r}")
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    a0, a1 = summary["powder_area_initial"], summary["powder_area_final"]
    if abs(a1 - a0) > 1e-12 * a0:
        fail(f"powder area not conserved: {a0} -> {a1}")
    if not summary["completed"]:
        fail("summary says the run did not complete")
    print(f"check_mill_run: {run} ok ({len(rows)} rows, {summary['broken_points']} broken points)")


if __name__ == "__main__":
    parser = cli_common.parser(__doc__, prog="check_mill_run.py")
    parser.add_argument("run", metavar="RUN_DIR", help="the folder cdbcm-mill wrote")
    parser.add_argument("revolutions", metavar="REVOLUTIONS", type=float, help="drum.revolutions of the run")
    parser.add_argument("samples", metavar="SAMPLES", type=cli_common.positive_int, help="output.samples of the run")
    args = parser.parse_args()
    main(args.run, args.revolutions, args.samples)
