#!/usr/bin/python3
"""Smoke test of tools/compare_siconos.py (a CTest test where siconos imports).

Runs compare_siconos.py once (1 repetition) on the files with the given cdbcm-fc2d binary and
checks that it exits 0, prints one table row per file with both iteration counts and a
ratio, and writes a JSON whose every file has, for both solvers, a finite independent error,
an iteration count and a positive median time; cdbcm must reach the tolerance on every file,
and a file in CSparse storage must have gone through the 2x2-block conversion (Siconos
reached it, with a finite error). Exit 0 when all holds, 1 otherwise (each failure printed).
"""
import json
import math
import os
import re
import subprocess
import sys

import cli_common  # tools/cli_common.py, beside this script


def main():
    parser = cli_common.parser(__doc__, prog="check_compare_siconos.py")
    cli_common.add_program(parser, "the cdbcm-fc2d binary")
    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder of compare_siconos.json")
    parser.add_argument("files", metavar="FILE.dat", nargs="+", help="FC2D problem files")
    args = parser.parse_args()
    program, out_dir, files = args.program, args.out_dir, args.files
    os.makedirs(out_dir, exist_ok=True)
    out_json = os.path.join(out_dir, "compare_siconos.json")
    if os.path.exists(out_json):
        os.remove(out_json)  # a stale file must not pass for this run's
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_siconos.py")
    proc = subprocess.run([sys.executable, script, "--program", program, "--repetitions", "1",
                           "--json", out_json] + files, capture_output=True, text=True)
    print(proc.stdout)
    problems = []
    if proc.returncode != 0:
        problems.append("compare_siconos.py exited %d: %s" % (proc.returncode, proc.stderr[-500:]))
    names = [os.path.basename(f)[:-4] for f in files]
    for n in names:
        # name, contacts, cdbcm/Siconos iterations, three errors, two times, the ratio
        row = r"^%s\s+\d+\s+\d+/\d+\s+(\S+\s+){5}\d+\.\d{3}\b" % re.escape(n[:36])
        if not re.search(row, proc.stdout, re.M):
            problems.append("no complete table row for %s" % n)
    try:
        with open(out_json) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        doc = None
        problems.append("no readable JSON at %s: %s" % (out_json, e))
    if doc is not None:
        for key in ("date", "machine", "command", "tolerance", "repetitions", "results"):
            if key not in doc:
                problems.append("JSON lacks %r" % key)
        results = {e.get("file"): e for e in doc.get("results", [])}
        for n, f in zip(names, files):
            e = results.get(n)
            if e is None:
                problems.append("JSON has no result for %s" % n)
                continue
            for label in ("cdbcm", "siconos"):
                s = e.get(label, {})
                if not (isinstance(s.get("iterations"), int) and s["iterations"] >= 0):
                    problems.append("%s %s: no iteration count (%s)" % (n, label, s.get("failure")))
                if not (isinstance(s.get("error"), float) and math.isfinite(s["error"])):
                    problems.append("%s %s: no finite independent error" % (n, label))
                if not (isinstance(s.get("median_seconds"), float) and s["median_seconds"] > 0):
                    problems.append("%s %s: no positive median time" % (n, label))
            if not e.get("cdbcm", {}).get("reaches_tolerance"):
                problems.append("%s: cdbcm did not reach the tolerance" % n)
            if not isinstance(e.get("ratio_cdbcm_over_siconos"), float):
                problems.append("%s: no time ratio" % n)
            with open(f) as fh:
                storage = [fh.readline() for _ in range(3)][2].strip()
            if e.get("converted_for_siconos") != (storage == "2"):
                problems.append("%s: storage %s but converted_for_siconos = %s"
                                % (n, storage, e.get("converted_for_siconos")))
    for p in problems:
        print("FAIL: " + p)
    print("%d problem(s)" % len(problems))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
