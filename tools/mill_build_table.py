#!/usr/bin/env python3
"""Builds and settles ball-mill presets and prints the 'builds' table of docs/mill.md.

For each preset: `cdbcm-mill --preset P --build-only` (placement and tessellation, timed as a
whole process), then `cdbcm-mill --preset P --stop-after-steps 1` (placement, settling,
tessellation and one step of the run), whose manifest.json holds the builder report measured
after settling. One preset at a time, so the timings are not of two runs sharing the cores.

usage: mill_build_table.py --program build/apps/cdbcm-mill --output-root /tmp/builds [PRESET...]
"""
import argparse
import json
import os
import subprocess
import sys
import time

PRESETS = ["ball_size_5mm", "ball_size_10mm", "ball_size_15mm", "ball_size_20mm", "ball_size_25mm",
           "ball_number_10", "ball_number_20", "ball_number_25", "ball_number_30", "ball_number_50"]

# Table 2 of [P]: filling degree, printed "V_b/V_p" (= 1 + V_b/V_p, physics.md section 6) and U.
TABLE2 = {
    "ball_size_5mm": (0.60, 3.3, 2.313),
    "ball_size_10mm": (0.60, 3.3, 2.405),
    "ball_size_15mm": (0.60, 3.3, 2.208),
    "ball_size_20mm": (0.60, 3.3, 2.306),
    "ball_size_25mm": (0.60, 3.3, 2.026),
    "ball_number_10": (0.2143, 1.644, 7.728),
    "ball_number_20": (0.3214, 2.288, 3.864),
    "ball_number_25": (0.3929, 2.61, 3.091),
    "ball_number_30": (0.4286, 2.931, 2.576),
    "ball_number_50": (0.6786, 4.219, 1.546),
}


def run(cmd, log):
    start = time.monotonic()
    with open(log, "w") as f:
        code = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    return code, time.monotonic() - start


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--program", required=True)
    ap.add_argument("--output-root", required=True)
    ap.add_argument("presets", nargs="*")
    a = ap.parse_args()
    presets = a.presets or PRESETS
    os.makedirs(a.output_root, exist_ok=True)
    rows = []
    for p in presets:
        out = os.path.join(a.output_root, p)
        os.makedirs(out, exist_ok=True)
        code, build_only = run([a.program, "--preset", p, "--build-only"], os.path.join(out, "build_only.json"))
        if code != 0:
            print(f"{p}: --build-only failed (exit {code}), see {out}/build_only.json", file=sys.stderr)
            rows.append((p, None, build_only, None))
            continue
        with open(os.path.join(out, "build_only.json")) as f:
            placed = json.load(f)
        # --stop-after-steps exits with 130 after the step, like an interrupted run.
        code, full = run([a.program, "--preset", p, "--output-dir", out, "--stop-after-steps", "1"],
                         os.path.join(out, "run.log"))
        if code not in (0, 130):
            print(f"{p}: the run failed (exit {code}), see {out}/run.log", file=sys.stderr)
            rows.append((p, placed, build_only, None))
            continue
        with open(os.path.join(out, "manifest.json")) as f:
            settled = json.load(f)["builder_report"]
        rows.append((p, placed, build_only, settled))
        print(f"{p}: build-only {build_only:.1f} s, settle {settled['settle_seconds']:.0f} s, "
              f"phi {settled['bed_packing_fraction']:.3f}", file=sys.stderr, flush=True)

    print("| Preset | particles | balls | build-only (s) | settle (s) | settled at (s sim.) | phi_bed "
          "| J_bed [P] | J_phi | V_b/V_p | 1 + V_b/V_p [P] | U [P] | deepest overlap (um) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p, placed, build_only, s in rows:
        if s is None:
            print(f"| `{p}` | failed | | {build_only:.1f} | | | | | | | | | |")
            continue
        j_p, col_p, u_p = TABLE2.get(p, (float("nan"),) * 3)
        ratio = s["ball_area"] / s["powder_area"]
        u = s["powder_area"] / ((1 - 0.8) * s["ball_area"]) if s["ball_area"] > 0 else float("inf")
        settled_at = f"{s['settle_time']:.2f}" + ("" if s["settled"] else " (limit)")
        print(f"| `{p}` | {s['particles']} | {s['balls']} | {build_only:.1f} | {s['settle_seconds']:.0f} "
              f"| {settled_at} | {s['bed_packing_fraction']:.3f} | {s['bed_filling_degree']:.3f} [{j_p:.3f}] "
              f"| {s['filling_degree_measured']:.3f} | {ratio:.3f} | {1 + ratio:.3f} [{col_p}] "
              f"| {u:.3f} [{u_p}] | {1e6 * max(s['max_overlap'], s['max_wall_overlap']):.1f} |")


if __name__ == "__main__":
    main()
