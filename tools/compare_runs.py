#!/usr/bin/env python3
"""Compares groups of cdbcm-mill runs (for example two solver settings over the same seeds).

    compare_runs.py --group loose='mill_runs/study/demo_loose_seed*' --group tight='mill_runs/study/demo_tight_seed*'

Reads summary.json and timeseries.csv of every run folder, and prints per group the mean and
seed-to-seed standard deviation of the end-of-run breakage statistics (broken points, S/S0,
<d>/<d0>, mean damage, fragments; from breakage_events.csv the share of the events that broke in
tension and the number of particles with at least one event), the mean NLGS sweeps per step, the
steps at the sweep cap and the wall time; then, for the first two groups, each statistic's
difference in units of the seed-to-seed scatter (the standard error of the difference of the means). |difference| < 2 is
"within seed-to-seed scatter". --json writes the same figures.
"""
import csv
import json
import math
import os
import sys

import cli_common  # tools/cli_common.py, beside this script

STATISTICS = [
    ("broken_points", "broken points"),
    ("specific_surface_ratio", "S/S0"),
    ("mean_size_ratio", "<d>/<d0>"),
    ("mean_damage", "mean damage"),
    ("fragments", "fragments"),
    ("tension_share", "tension share"),
    ("broken_particles", "particles with events"),
]
COSTS = [("iterations_mean", "sweeps per step"), ("unconverged_steps", "steps at the cap"),
         ("wall_seconds", "wall time (s)")]


def read_run(folder):
    path = os.path.join(folder, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"compare_runs: {path}: {e}")
    if not summary.get("completed", False):
        sys.exit(f"compare_runs: {folder} did not complete")
    # The time series' iterations_mean is per sample interval; weight the intervals equally.
    means = []
    with open(os.path.join(folder, "timeseries.csv")) as f:
        for row in csv.DictReader(f):
            if float(row["time"]) > 0:
                means.append(float(row["iterations_mean"]))
    summary["iterations_mean"] = sum(means) / len(means) if means else 0.0
    # Breakage events: the mode of each broken point (tension or shear) and its parent particle.
    events_path = os.path.join(folder, "breakage_events.csv")
    try:
        with open(events_path) as f:
            events = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"compare_runs: {events_path}: {e}")
    if events and not {"mode", "parent"} <= set(events[0]):
        sys.exit(f"compare_runs: {events_path}: expected the columns mode and parent")
    tension = sum(1 for e in events if e["mode"] == "tension")
    summary["tension_share"] = tension / len(events) if events else 0.0
    summary["broken_particles"] = len({e["parent"] for e in events})
    return summary


def mean_std(values):
    m = sum(values) / len(values)
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else 0.0
    return m, s


def main():
    ap = cli_common.parser(__doc__)
    cli_common.add_group_option(ap)
    ap.add_argument("--json")
    args = ap.parse_args()
    groups = {}
    for name, folders in cli_common.run_groups(ap, args.group):
        groups[name] = [read_run(d) for d in folders]

    result = {}
    names = list(groups)
    header = f"{'':22s}" + "".join(f"{n + ' (' + str(len(groups[n])) + ' runs)':>28s}" for n in names)
    if len(names) >= 2:
        header += f"{'difference / scatter':>24s}"
    print(header)
    for key, label in STATISTICS + COSTS:
        line = f"{label:22s}"
        stats = {}
        for n in names:
            m, s = mean_std([float(r[key]) for r in groups[n]])
            stats[n] = (m, s, len(groups[n]))
            line += f"{m:>16.6g} +- {s:<8.3g}"
        if len(names) >= 2 and (key, label) in STATISTICS:
            (m1, s1, n1), (m2, s2, n2) = stats[names[0]], stats[names[1]]
            se = math.sqrt(s1 * s1 / n1 + s2 * s2 / n2)
            z = (m2 - m1) / se if se > 0 else (0.0 if m1 == m2 else math.inf)
            line += f"{z:>24.2f}"
            stats["difference_over_scatter"] = z
        print(line)
        result[key] = {n: {"mean": v[0], "std": v[1], "runs": v[2]} if isinstance(v, tuple) else v
                       for n, v in stats.items()}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
