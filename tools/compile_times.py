#!/usr/bin/env python3
"""Compile time of the test suite, per translation unit, from a Ninja build log.

Configures a fresh Ninja build of the tests alone (no benchmarks, examples or programs) whose
every compiler call runs under /usr/bin/time, builds it with a given number of jobs, and reports
the CPU time (user + system) of each translation unit: the total, the sum per target and the
slowest units. CPU time, unlike wall time, hardly changes when other jobs share the machine;
the build's wall time is printed too, with the load average, for what it is worth.

    tools/compile_times.py [--build-dir build/compile-times] [--jobs 2] [--top 10] [--json out.json]
"""
import collections
import json
import os
import shutil
import subprocess
import sys
import time

import cli_common  # tools/cli_common.py, beside this script


def main():
    ap = cli_common.parser(__doc__)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--build-dir", default=os.path.join(root, "build", "compile-times"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--json", help="also write the figures to this file")
    args = ap.parse_args()
    if shutil.which("ninja") is None:
        sys.exit("compile_times: needs ninja (Debian package ninja-build)")
    if args.jobs < 1:
        sys.exit(f"compile_times: --jobs must be >= 1, got {args.jobs}")

    shutil.rmtree(args.build_dir, ignore_errors=True)
    os.makedirs(args.build_dir)
    cpu_log = os.path.join(args.build_dir, "compile_cpu.log")
    launcher = os.path.join(args.build_dir, "timed_compile.sh")
    with open(launcher, "w") as f:
        # One line per compiler call: CPU seconds (user system) and the object it wrote.
        f.write("#!/bin/sh\nout=unknown\nprev=\nfor a in \"$@\"; do [ \"$prev\" = -o ] && out=$a; prev=$a; done\n"
                f"exec /usr/bin/time -a -o {cpu_log} -f \"%U %S $out\" \"$@\"\n")
    os.chmod(launcher, 0o755)
    subprocess.run(["cmake", "-S", root, "-B", args.build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                    f"-DCMAKE_CXX_COMPILER_LAUNCHER={launcher}",
                    "-DCDBCM_WARNINGS_AS_ERRORS=ON", "-DCDBCM_BUILD_BENCHMARKS=OFF", "-DCDBCM_BUILD_EXAMPLES=OFF",
                    "-DCDBCM_BUILD_APPS=OFF"], check=True, stdout=subprocess.DEVNULL)
    start = time.monotonic()
    subprocess.run(["ninja", "-C", args.build_dir, "-j", str(args.jobs)], check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start

    objects = []
    with open(cpu_log) as log:
        for line in log:
            fields = line.split()
            if len(fields) == 3 and fields[2].endswith(".o"):
                objects.append((fields[2], float(fields[0]) + float(fields[1])))
    per_module = collections.defaultdict(float)
    for output, seconds in objects:
        # tests/CMakeFiles/cdbcm_test_<module>.dir/<module>/<file>.o -> <module>
        target = output.split("CMakeFiles/")[-1].split(".dir/")[0]
        per_module[target] += seconds
    total = sum(s for _, s in objects)
    print(f"test suite: {len(objects)} translation units, {total:.1f} s of compiler CPU time; "
          f"build wall time {wall:.1f} s with -j{args.jobs} (load average {os.getloadavg()[0]:.2f} at the end)")
    print("per target:")
    for target, seconds in sorted(per_module.items(), key=lambda kv: -kv[1]):
        print(f"  {seconds:8.1f} s  {target}")
    print(f"slowest {args.top} translation units:")
    for output, seconds in sorted(objects, key=lambda o: -o[1])[: args.top]:
        print(f"  {seconds:8.1f} s  {output}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"jobs": args.jobs, "wall_seconds": wall, 
                       "objects": len(objects), "cpu_seconds": total, "per_target": per_module,
                       "load_average_at_end": os.getloadavg()[0]}, f, indent=2)


if __name__ == "__main__":
    main()
