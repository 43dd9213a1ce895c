#!/usr/bin/python3
"""Side by side on the FC2D files: cdbcm's Delassus-level NLGS against Siconos' 2D NSGS.

For every repetition, one cdbcm-fc2d process solves every file, then one Python process
(this script again, in its worker mode) solves every file with Siconos (fc2d_driver with
SICONOS_FRICTION_2D_NSGS): cdbcm, Siconos, cdbcm, Siconos, ... so that both see the same
background load of a shared machine and both start each repetition from a fresh process
(cold caches alike); the per-file figure is the median over the repetitions. Both solve
from zero impulses with the same tolerance and sweep cap; cdbcm runs with cdbcm-fc2d's own
defaults unless --cdbcm-options says otherwise: sweeps in storage order, the order of Siconos'
NSGS, with the focused passes over the contacts that carry the residual (--focus-sweeps 0
for plain sweeps).

Timing:
  cdbcm    the seconds cdbcm-fc2d prints for the solve (solver construction + sweeps +
           error checks), measured inside the process: process start-up and file reading
           are excluded.
  Siconos  time.perf_counter() around the fc2d_driver call alone (the problem is read
           before; the call includes the overhead of the Python-to-C wrapper).

Both solutions are judged by the same independent function, natural_map_error of
../shared/tools/fc2d_check.py applied to the original file's W, q and mu (relative to |q|,
absolute when |q| <= 2.2e-16). cdbcm stops on that measure; Siconos stops on its own
criterion (relative change of r between sweeps, then its fc2d_compute_error, which divides
by max(|r|, |u|, |q|)), so the table also says whether each solver reached the tolerance
on the independent measure.

Siconos 4.4's fc2d_driver accepts dense (0) and 2x2-block (1) storage only: a file in
CSparse storage (2) is rewritten in 2x2-block storage under a temporary directory (values
printed with 17 significant digits, so the matrix is the same doubles), read back by
Siconos' own reader; --keep-converted keeps these copies.

Exit status: 0 when both solvers ran on every file (whatever the result), 1 when a run
failed (cdbcm-fc2d could not run, or Siconos raised on a file; both are reported), 2 on bad
usage or when siconos cannot be imported.
"""
import argparse
import importlib.util
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_PROGRAM = os.path.join(REPO, "build", "release", "apps", "cdbcm-fc2d")
DEFAULT_CHECKER = os.path.join(REPO, "..", "shared", "tools", "fc2d_check.py")
DEFAULT_DATA = os.path.join(REPO, "..", "shared", "data", "fc2d")
Q_ZERO = 2.2e-16  # below this |q| the independent error is absolute (data README)


def load_checker(path):
    """Import the independent checker from its file (it is not a package)."""
    spec = importlib.util.spec_from_file_location("fc2d_check", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def independent_error(checker, problem, r):
    """Natural-map error of r for the original problem, as fc2d_check.py reports it."""
    r = np.asarray(r, dtype=float).reshape(-1)
    if r.size != 2 * problem["nc"] or not np.all(np.isfinite(r)):
        return math.inf
    rel, absolute = checker.natural_map_error(problem["W"], problem["q"], problem["mu"], r)[:2]
    return absolute if np.linalg.norm(problem["q"]) <= Q_ZERO else rel


def write_block_storage(problem, path):
    """Write problem in the FC2D text layout with W in 2x2-block storage (code 1).

    The layout is the one Siconos writes for a SparseBlockStructuredMatrix (and that the
    2x2-block files of the suite use): number of blocks, block row and column counts, the
    cumulated block sizes, the block row pointer and column index arrays, then each block
    as its index and its four values in column-major order. Every diagonal block is kept,
    even if zero, since Siconos' NSGS builds each local problem from it."""
    nc = problem["nc"]
    W = problem["W"].tocoo()
    blocks = {}
    for i, j, x in zip(W.row, W.col, W.data):
        key = (int(i) // 2, int(j) // 2)
        blk = blocks.setdefault(key, np.zeros((2, 2)))
        blk[i % 2, j % 2] += x
    for c in range(nc):
        blocks.setdefault((c, c), np.zeros((2, 2)))
    keys = sorted(blocks)
    row_ptr = [0] * (nc + 1)
    for bi, _ in keys:
        row_ptr[bi + 1] += 1
    for c in range(nc):
        row_ptr[c + 1] += row_ptr[c]
    cumulated = " ".join(str(2 * (c + 1)) for c in range(nc))
    out = ["2", str(nc), "1", str(2 * nc), str(2 * nc),
           str(len(keys)), str(nc), str(nc), cumulated, cumulated,
           str(nc + 1), str(len(keys)),
           " ".join(str(p) for p in row_ptr), " ".join(str(bj) for _, bj in keys)]
    for k, key in enumerate(keys):
        b = blocks[key]
        out.append(str(k))
        out.extend("%.17g" % v for v in (b[0, 0], b[1, 0], b[0, 1], b[1, 1]))
    out.extend("%.17g" % v for v in problem["q"])
    out.extend("%.17g" % v for v in problem["mu"])
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def run_cdbcm(program, files, tolerance, max_iterations, extra, solution_dir):
    """One cdbcm-fc2d process over every file. Returns ({name: row}, exit status, stderr)."""
    cmd = [program, "--tolerance", repr(tolerance), "--max-iterations", str(max_iterations),
           "--solution-out", solution_dir] + list(extra) + list(files)
    proc = subprocess.run(cmd, capture_output=True, text=True)
    rows = {}
    for line in proc.stdout.splitlines()[1:]:  # after the header line
        t = line.split()
        if len(t) < 5:
            continue
        rows[t[0]] = dict(contacts=int(t[1]), iterations=int(t[2]), own_error=float(t[3]),
                          seconds=float(t[4]), converged="NOT" not in t[5:])
    return rows, proc.returncode, proc.stderr.strip()


def siconos_worker(files, tolerance, max_iterations, solution_dir):
    """Worker mode: solve each file once with Siconos, one JSON line per file on stdout."""
    import siconos.numerics as sn
    os.makedirs(solution_dir, exist_ok=True)
    for f in files:
        name = os.path.basename(f)[:-4]
        problem = sn.frictionContact_new_from_filename(f)
        options = sn.SolverOptions(sn.SICONOS_FRICTION_2D_NSGS)
        options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = max_iterations
        options.dparam[sn.SICONOS_DPARAM_TOL] = tolerance
        n = 2 * problem.numberOfContacts
        r = np.zeros(n)  # NSGS starts from the r it is given: zero, as cdbcm
        u = np.zeros(n)
        start = time.perf_counter()
        try:
            info = sn.fc2d_driver(problem, r, u, options)
        except Exception as e:  # Siconos raises RuntimeError with its message; report it
            seconds = time.perf_counter() - start
            row = dict(file=name, failed=" ".join(str(e).split()), seconds=seconds)
        else:
            seconds = time.perf_counter() - start
            row = dict(file=name, info=int(info), seconds=seconds,
                       iterations=int(options.iparam[sn.SICONOS_IPARAM_ITER_DONE]),
                       own_error=float(options.dparam[sn.SICONOS_DPARAM_RESIDU]))
            np.savetxt(os.path.join(solution_dir, name + ".r.txt"), r, fmt="%.17g")
        print(json.dumps(row), flush=True)


def run_siconos(files, tolerance, max_iterations, solution_dir):
    """One worker process over every file. Returns ({name: row}, exit status, stderr)."""
    cmd = [sys.executable, os.path.abspath(__file__), "--siconos-worker", solution_dir,
           "--tolerance", repr(tolerance), "--max-iterations", str(max_iterations)] + list(files)
    proc = subprocess.run(cmd, capture_output=True, text=True)
    rows = {}
    for line in proc.stdout.splitlines():
        if line.startswith("{"):
            row = json.loads(line)
            rows[row.pop("file")] = row
    return rows, proc.returncode, proc.stderr.strip()


def fmt_e(x):
    return "-" if x is None else ("inf" if math.isinf(x) else "%.3e" % x)


def fmt_s(x):
    return "-" if x is None else "%.3g" % x


def summarize(label, runs, tolerance):
    """Per-solver summary of one file over the repetitions."""
    ok = [x for x in runs if "failed" not in x]
    e = dict(runs=len(runs), failed_runs=len(runs) - len(ok))
    if not ok:
        e["failure"] = runs[-1]["failed"] if runs else "no run"
        return e
    e.update(iterations=ok[-1]["iterations"], own_error=ok[-1]["own_error"],
             error=max(x["error"] for x in ok),  # the worst run, on the independent measure
             iterations_all_runs=sorted({x["iterations"] for x in ok}),
             median_seconds=statistics.median(x["seconds"] for x in ok),
             seconds=[x["seconds"] for x in ok])
    e["reaches_tolerance"] = e["error"] <= tolerance
    if label == "siconos":
        e["info"] = ok[-1]["info"]
    if len(ok) < len(runs):
        e["failure"] = next(x["failed"] for x in runs if "failed" in x)
    return e


def main():
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog="Timing, error measures and file conversion: see the head of this file.")
    parser.add_argument("files", nargs="*",
                        help="FC2D .dat files (default: every file of ../shared/data/fc2d/)")
    parser.add_argument("--program", default=DEFAULT_PROGRAM,
                        help="cdbcm-fc2d binary (default: build/release/apps/cdbcm-fc2d)")
    parser.add_argument("--checker", default=DEFAULT_CHECKER,
                        help="independent checker providing read_dat and natural_map_error "
                             "(default: ../shared/tools/fc2d_check.py)")
    parser.add_argument("--repetitions", type=int, default=5,
                        help="alternating runs of each solver; times are medians (default 5)")
    parser.add_argument("--tolerance", type=float, default=1e-5,
                        help="tolerance given to both solvers (default 1e-5)")
    parser.add_argument("--max-iterations", type=int, default=10000,
                        help="sweep cap given to both solvers (default 10000)")
    parser.add_argument("--cdbcm-options", default="",
                        help="further options for cdbcm-fc2d, one string (default: none, cdbcm-fc2d's own "
                             "defaults: storage order like Siconos' NSGS, with the focused passes)")
    parser.add_argument("--json", metavar="PATH", help="write the results to PATH")
    parser.add_argument("--keep-converted", metavar="DIR",
                        help="write the 2x2-block copies of CSparse files to DIR and keep them")
    parser.add_argument("--siconos-worker", metavar="DIR", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.siconos_worker:
        siconos_worker(args.files, args.tolerance, args.max_iterations, args.siconos_worker)
        return
    if args.repetitions < 1:
        parser.error("--repetitions must be >= 1")
    files = args.files or sorted(os.path.join(DEFAULT_DATA, f) for f in os.listdir(DEFAULT_DATA)
                                 if f.endswith(".dat"))
    if not os.access(args.program, os.X_OK):
        parser.error("cdbcm-fc2d not found at %s (build it or give --program)" % args.program)
    try:
        import siconos.numerics  # noqa: F401  (checked here, before any run; the workers use it)
    except ImportError as e:
        print("compare_siconos: cannot import siconos.numerics (%s); it is Debian's "
              "python3-siconos, for /usr/bin/python3" % e, file=sys.stderr)
        sys.exit(2)
    checker = load_checker(args.checker)
    extra = shlex.split(args.cdbcm_options)

    work = tempfile.TemporaryDirectory(prefix="compare_siconos_")
    convert_dir = args.keep_converted or work.name
    os.makedirs(convert_dir, exist_ok=True)
    names, original, converted, siconos_files = [], {}, {}, []
    for f in files:
        name = os.path.basename(f)[:-4]
        names.append(name)
        original[name] = checker.read_dat(f)
        path = f
        if original[name]["storage"] == 2:
            path = os.path.join(convert_dir, name + ".dat")
            write_block_storage(original[name], path)
            converted[name] = path
        siconos_files.append(path)

    runs = {"cdbcm": {n: [] for n in names}, "siconos": {n: [] for n in names}}
    failures = []
    for rep in range(args.repetitions):
        for label in ("cdbcm", "siconos"):
            soldir = os.path.join(work.name, "%s_%d" % (label, rep))
            if label == "cdbcm":
                rows, status, stderr = run_cdbcm(args.program, files, args.tolerance,
                                                 args.max_iterations, extra, soldir)
                bad_status = status not in (0, 1)  # 1: a file not solved to the tolerance
            else:
                rows, status, stderr = run_siconos(siconos_files, args.tolerance,
                                                   args.max_iterations, soldir)
                bad_status = status != 0
            if bad_status:
                failures.append("%s run %d: exit status %d: %s" % (label, rep, status, stderr[-300:]))
            for n in names:
                row = rows.get(n, dict(failed="no result (process exit status %d)" % status))
                if "failed" not in row:
                    path = os.path.join(soldir, n + ".r.txt")
                    r = np.loadtxt(path).reshape(-1) if os.path.exists(path) else np.array([])
                    row["error"] = independent_error(checker, original[n], r)
                runs[label][n].append(row)

    results = []
    for n in names:
        entry = dict(file=n, contacts=original[n]["nc"], storage=original[n]["storage"],
                     converted_for_siconos=n in converted)
        for label in ("cdbcm", "siconos"):
            entry[label] = summarize(label, runs[label][n], args.tolerance)
            if "failure" in entry[label]:
                failures.append("%s on %s: %s" % (label, n, entry[label]["failure"]))
        c, s = entry["cdbcm"], entry["siconos"]
        if "median_seconds" in c and "median_seconds" in s and s["median_seconds"] > 0:
            entry["ratio_cdbcm_over_siconos"] = c["median_seconds"] / s["median_seconds"]
            # the fastest run of each, the figure least inflated by other load on the machine
            entry["ratio_of_fastest_runs"] = min(c["seconds"]) / min(s["seconds"])
            entry["cdbcm_at_least_2x_faster"] = entry["ratio_cdbcm_over_siconos"] <= 0.5
            entry["cdbcm_iterations_not_more"] = c["iterations"] <= s["iterations"]
        results.append(entry)

    print("%-36s %6s %11s %10s %10s %10s %10s %10s %7s %7s" %
          ("file", "nc", "iter c/S", "err c", "err S", "S own", "median c", "median S", "c/S",
           "min c/S"))
    for e in results:
        c, s = e["cdbcm"], e["siconos"]
        flags = []
        for label, x in (("cdbcm", c), ("Siconos", s)):
            if "error" in x and not x["reaches_tolerance"]:
                flags.append("%s above tol" % label)
            if "failure" in x:
                flags.append("%s FAILED: %s" % (label, x["failure"][:70]))
        ratio = e.get("ratio_cdbcm_over_siconos")
        fastest = e.get("ratio_of_fastest_runs")
        print("%-36s %6d %11s %10s %10s %10s %10s %10s %7s %7s %s" %
              (e["file"][:36], e["contacts"],
               "%s/%s" % (c.get("iterations", "-"), s.get("iterations", "-")),
               fmt_e(c.get("error")), fmt_e(s.get("error")), fmt_e(s.get("own_error")),
               fmt_s(c.get("median_seconds")), fmt_s(s.get("median_seconds")),
               "-" if ratio is None else "%.3f" % ratio,
               "-" if fastest is None else "%.3f" % fastest, "; ".join(flags)))
    print("c = cdbcm (cdbcm-fc2d %s), S = Siconos NSGS; err: independent natural-map error "
          "(worst run), S own: Siconos' own final error; times: median of %d alternating runs (s); "
          "c/S: ratio of the medians, min c/S: of the fastest runs" % (" ".join(extra), args.repetitions))
    for f in failures:
        print("FAILURE: " + f)

    if args.json:
        doc = dict(
            date=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            machine=dict(node=platform.node(), cpus=os.cpu_count(), machine=platform.machine(),
                         load_average_at_end=list(os.getloadavg())),
            command=" ".join(["tools/compare_siconos.py"] + sys.argv[1:]),
            cdbcm=dict(program=os.path.relpath(args.program, REPO), options=extra,
                       timing="seconds printed by cdbcm-fc2d: solver construction + solve, in-process"),
            siconos=dict(package="python3-siconos 4.4 (Debian)", solver="SICONOS_FRICTION_2D_NSGS",
                         other_options="Siconos defaults",
                         timing="time.perf_counter() around fc2d_driver"),
            tolerance=args.tolerance, max_iterations=args.max_iterations,
            repetitions=args.repetitions,
            error_measure="natural_map_error of fc2d_check.py on the original file: relative to |q|, "
                          "absolute when |q| <= 2.2e-16; 'error' is the worst over the runs",
            results=results, failures=failures)
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    work.cleanup()
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
