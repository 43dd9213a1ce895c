#!/usr/bin/env python3
"""The grinding kinetics of groups of cdbcm-mill runs: how fast each case grinds, revolution by
revolution, and where the drum's work goes (the measures behind the paper's findings on ball
size and ball number).

    grinding_kinetics.py --group 'N_b = 2=runs/trends/ball_number_2_seed*' \\
        --group 'N_b = 8=runs/trends/ball_number_8_seed*' [--markdown FILE] [--json FILE]

For every run folder (timeseries.csv, summary.json) and then per group as the mean and the
seed-to-seed standard deviation:

- the drop of <d>/<d0> within each whole revolution (revolution 1 is [0, 1), and so on): a sigmoid
  (slow start, fast middle, slow end) shows small drops first, large ones in the middle and small
  ones again at the end;
- the revolutions at which <d>/<d0> first falls to 0.9 and to 0.7 ("-" where a run never does;
  the group's mean is then over the runs that did, their number in brackets);
- the end-of-run <d>/<d0> and S/S0;
- the drum's work per revolution (J/m: the power the charge draws), the share of the dissipation
  in ball-ball contacts (the paper's reading of the crowded N_b = 50 case: the balls' energy goes
  into each other), the share dissipated at the drum wall (near 1 when the charge slips on the
  smooth wall as a block instead of being lifted: docs/decisions.md, "Wall friction of its own"),
  and the new specific surface per unit of the drum's work, (S/S0 - 1) per J/m (the energy
  efficiency of the grinding).

The groups' cases must share the drum and its sampling (the same preset under the configs). A run
that did not complete is refused by name, unless --partial is given: then a run still going or
stopped (a long run between its checkpoints and --resume) counts with the revolutions it has
written, and the tables say how many of a group's runs are partial. The drops are tabulated up to
the shortest run's last whole revolution.

Where the series has it, the end-of-run area-weighted <d>/<d0> (mean_size_ratio_area_weighted) is
given beside the number mean: it weighs each fragment by its area, so it falls only when mass moves
to small fragments, while the number mean also falls when chips split off a large particle.
"""
import csv
import json
import math
import os
import sys

import cli_common  # tools/cli_common.py, beside this script

DISSIPATION = ["dissipated_ball_ball", "dissipated_ball_powder", "dissipated_powder_powder", "dissipated_wall_ball",
               "dissipated_wall_powder", "dissipated_bond_breakage"]
THRESHOLDS = [0.9, 0.7]


def fail(message):
    sys.exit(f"grinding_kinetics: {message}")


def read_run(folder, partial=False):
    """One run's kinetics: per-revolution drops, threshold crossings, final state and energy. With
    `partial`, a run that has not completed (or has no summary.json yet) counts with what it wrote."""
    summary_path = os.path.join(folder, "summary.json")
    completed = False
    try:
        with open(summary_path) as f:
            completed = bool(json.load(f).get("completed", False))
    except FileNotFoundError:
        if not partial:
            fail(f"{summary_path}: no such file (a run still going? --partial counts it as far as it got)")
    except (OSError, ValueError) as e:
        fail(f"{summary_path}: {e}")
    if not completed and not partial:
        fail(f"{folder} did not complete (--partial counts it as far as it got)")
    series_path = os.path.join(folder, "timeseries.csv")
    try:
        with open(series_path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{series_path}: {e}")
    needed = {"revolutions", "mean_size_ratio", "specific_surface_ratio", "drum_work", *DISSIPATION}
    if not rows or not needed <= set(rows[0]):
        fail(f"{series_path}: expected rows with the columns {', '.join(sorted(needed))}")
    rev = [float(r["revolutions"]) for r in rows]
    size = [float(r["mean_size_ratio"]) for r in rows]

    def size_at(revolution):
        """<d>/<d0> at a revolution, linear between the samples (the series is sampled densely)."""
        for k in range(1, len(rev)):
            if rev[k] >= revolution:
                w = (revolution - rev[k - 1]) / (rev[k] - rev[k - 1]) if rev[k] > rev[k - 1] else 1.0
                return size[k - 1] + w * (size[k] - size[k - 1])
        return size[-1]

    # Whole revolutions sampled: the last sample lands within a step of the run's target.
    whole = int(math.floor(rev[-1] + 1e-3))
    drops = [size_at(n) - size_at(n + 1) for n in range(whole)]
    crossings = {}
    for threshold in THRESHOLDS:
        crossings[threshold] = next((r for r, d in zip(rev, size) if d <= threshold), None)
    last = rows[-1]
    work = float(last["drum_work"])
    dissipated = sum(float(last[k]) for k in DISSIPATION)
    weighted = last.get("mean_size_ratio_area_weighted")
    return {
        "folder": folder,
        "completed": completed,
        "revolutions": rev[-1],
        "drops": drops,
        "crossings": crossings,
        "mean_size_ratio": size[-1],
        "mean_size_ratio_area_weighted": float(weighted) if weighted not in (None, "") else None,
        "specific_surface_ratio": float(last["specific_surface_ratio"]),
        "work_per_revolution": work / rev[-1] if rev[-1] > 0 else float("nan"),
        "ball_ball_share": float(last["dissipated_ball_ball"]) / dissipated if dissipated > 0 else float("nan"),
        "wall_share": (float(last["dissipated_wall_ball"]) + float(last["dissipated_wall_powder"])) / dissipated
        if dissipated > 0 else float("nan"),
        "surface_per_work": (float(last["specific_surface_ratio"]) - 1.0) / work if work > 0 else float("nan"),
    }


def mean_std(values):
    values = [v for v in values if v is not None and not math.isnan(v)]
    if not values:
        return None, None, 0
    m = sum(values) / len(values)
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else 0.0
    return m, s, len(values)


def group_figures(runs):
    whole = min(len(r["drops"]) for r in runs)
    figures = {"runs": len(runs), "partial": sum(not r["completed"] for r in runs),
               "revolutions": min(r["revolutions"] for r in runs),
               "drops": [mean_std([r["drops"][n] for r in runs]) for n in range(whole)]}
    figures["crossings"] = {t: mean_std([r["crossings"][t] for r in runs]) for t in THRESHOLDS}
    for key in ("mean_size_ratio", "mean_size_ratio_area_weighted", "specific_surface_ratio",
                "work_per_revolution", "ball_ball_share", "wall_share", "surface_per_work"):
        figures[key] = mean_std([r[key] for r in runs])
    return figures


def fmt(stat, digits):
    m, s, _ = stat
    return "-" if m is None else f"{m:.{digits}f} ± {s:.{digits}f}"


def runs_cell(f):
    """The runs column: their number, and how many are partial and how far the shortest got."""
    if f["partial"] == 0:
        return str(f["runs"])
    return f"{f['runs']} ({f['partial']} partial, from {f['revolutions']:.2f} revolutions)"


def markdown(groups):
    whole = min(len(f["drops"]) for _, f in groups)
    lines = ["Drop of <d>/<d0> within each revolution (mean ± seed-to-seed standard deviation):", "",
             "| case | runs | " + " | ".join(f"rev {n + 1}" for n in range(whole)) + " |",
             "|---|---|" + "---|" * whole]
    for label, f in groups:
        lines.append(f"| {label} | {runs_cell(f)} | " + " | ".join(fmt(d, 3) for d in f["drops"][:whole]) + " |")
    lines += ["", "| case | <d>/<d0> | area-weighted <d>/<d0> | S/S0 | revolutions to <d>/<d0> = 0.9 | to 0.7 "
              "| drum work per revolution (J/m) | ball-ball share of the dissipation | wall share "
              "| (S/S0 - 1) per J/m of drum work |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for label, f in groups:
        cross = []
        for t in THRESHOLDS:
            m, s, n = f["crossings"][t]
            cross.append("-" if m is None else f"{m:.2f} ± {s:.2f}" + ("" if n == f["runs"] else f" [{n}]"))
        lines.append(f"| {label} | {fmt(f['mean_size_ratio'], 3)} | {fmt(f['mean_size_ratio_area_weighted'], 3)} | "
                     f"{fmt(f['specific_surface_ratio'], 3)} | "
                     f"{cross[0]} | {cross[1]} | {fmt(f['work_per_revolution'], 3)} | {fmt(f['ball_ball_share'], 3)} | "
                     f"{fmt(f['wall_share'], 3)} | {fmt(f['surface_per_work'], 3)} |")
    return "\n".join(lines) + "\n"


def main():
    ap = cli_common.parser(__doc__)
    cli_common.add_group_option(ap)
    ap.add_argument("--markdown", help="also write the tables to this file")
    ap.add_argument("--json", help="write every run's and group's figures to this file")
    ap.add_argument("--partial", action="store_true",
                    help="count runs that have not completed (still going, or stopped for --resume) as far as "
                         "they got")
    args = ap.parse_args()
    groups, per_run = [], {}
    for label, folders in cli_common.run_groups(ap, args.group):
        runs = [read_run(f, args.partial) for f in folders]
        groups.append((label, group_figures(runs)))
        per_run[label] = runs
    text = markdown(groups)
    print(text, end="")
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"groups": {label: figures for label, figures in groups}, "runs": per_run}, f, indent=1,
                      default=str)


if __name__ == "__main__":
    main()
