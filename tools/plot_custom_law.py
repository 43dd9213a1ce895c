#!/usr/bin/env python3
"""Figure of a 05_custom_law run: bonded_cell (default) against softening_bond on the crushing test.

Reads RUN_DIR/force_curve_default.csv, force_curve_softening.csv and strengths.csv and writes
RUN_DIR/custom_law.png (or PATH): left, F/(C_n D) against approach/D for the first seed, both laws;
right, the strength F/(C_n D) per seed for both laws. C_n and D are the crushing test's defaults
(1e6 Pa, 2.5e-3 m) unless the comment line of strengths.csv gives others.
"""
import csv
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cli_common  # noqa: E402  (tools/cli_common.py, beside this script)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def header_values(path):
    """C_n, D and the soft factor from the comment line of strengths.csv."""
    c_n, diameter, factor = 1e6, 2.5e-3, None
    with open(path) as f:
        first = f.readline()
    if first.startswith("#"):
        m = re.search(r"D = ([0-9.eE+-]+) m", first)
        if m:
            diameter = float(m.group(1))
        m = re.search(r"C_n = ([0-9.eE+-]+) Pa", first)
        if m:
            c_n = float(m.group(1))
        m = re.search(r"epsilon_soft = ([0-9.eE+-]+) epsilon", first)
        if m:
            factor = float(m.group(1))
    return c_n, diameter, factor


def main(run_dir, dpi, output):
    strengths_path = os.path.join(run_dir, "strengths.csv")
    c_n, diameter, factor = header_values(strengths_path)
    scale = c_n * diameter
    rows = read_rows(strengths_path)
    soft_label = "softening_bond" + (f" (epsilon_soft = {factor:g} epsilon)" if factor else "")

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for name, label, color in (("default", "bonded_cell (default)", "C0"), ("softening", soft_label, "C3")):
        curve = read_rows(os.path.join(run_dir, f"force_curve_{name}.csv"))
        x = [float(r["approach_m"]) / diameter for r in curve]
        y = [float(r["force_N_per_m"]) / scale for r in curve]
        a.plot(x, y, lw=1, color=color, label=label)
        split = float(rows[0][f"{name}_split_over_D"])
        if split >= 0:
            a.axvline(split, color=color, ls="--", lw=0.8)
    splits = [float(rows[0][f"{n}_split_over_D"]) for n in ("default", "softening")]
    if max(splits) > 0:
        a.set_xlim(0, 1.6 * max(splits))  # the run goes on a little after the split; zoom on the peak
    a.set_xlabel("platen approach / D")
    a.set_ylabel("F / (C_n D)")
    a.set_title(f"seed {rows[0]['seed']}: force curves (dashed: first split)", fontsize=9)
    a.grid(alpha=0.3)
    a.legend(fontsize=8)

    seeds = [int(r["seed"]) for r in rows]
    d = [float(r["default_F_over_CnD"]) for r in rows]
    s = [float(r["softening_F_over_CnD"]) for r in rows]
    wd = sum(float(r["default_work_to_split_J_per_m"]) for r in rows) / len(rows)
    ws = sum(float(r["softening_work_to_split_J_per_m"]) for r in rows) / len(rows)
    width = 0.4
    b.bar([k - width / 2 for k in seeds], d, width, color="C0", label=f"bonded_cell, mean {sum(d) / len(d):.3g}")
    b.bar([k + width / 2 for k in seeds], s, width, color="C3",
          label=f"softening_bond, mean {sum(s) / len(s):.3g}")
    b.set_xticks(seeds)
    b.set_xlabel("seed")
    b.set_ylabel("strength F / (C_n D)")
    b.set_title(f"{len(rows)} seeds; mean work to split {wd * 1e3:.3g} vs {ws * 1e3:.3g} mJ/m", fontsize=9)
    b.grid(alpha=0.3, axis="y")
    b.legend(fontsize=8)
    fig.suptitle("pentagon D = %g mm, crushing test defaults" % (diameter * 1e3), fontsize=9)
    path = output or os.path.join(run_dir, "custom_law.png")
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    parser = cli_common.parser(__doc__, prog="plot_custom_law.py")
    cli_common.add_run_dir(parser, "the folder 05_custom_law wrote")
    cli_common.add_figure_options(parser, output=True)
    args = parser.parse_args()
    main(args.run_dir, args.dpi, args.output)
