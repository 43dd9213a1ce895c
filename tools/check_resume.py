#!/usr/bin/python3
"""Checks cdbcm-mill's checkpoints and --resume end to end (docs/mill.md, "Checkpoints and resume").

Every scenario first makes (or reuses) run A, uninterrupted, in WORK_DIR/A; then interrupts a
second run of the same config in one way, resumes it with --resume, and requires its
timeseries.csv, breakage_events.csv, run.pvd and frames/ to be byte-identical to A's and its
summary.json equal except the wall-clock field. Scenarios:
  reference       only makes run A
  stop            --stop-after-steps (what Ctrl-C does: checkpoint, exit 130)
  sigint          a real SIGINT once the first checkpoint exists
  crash           --crash-after-steps (dies with exit 137, nothing flushed)
  crash_in_write  --crash-during-checkpoint 2 (dies half-way through the second checkpoint)
  kill9           a real SIGKILL once the first checkpoint exists
  mismatch        --resume with another config is refused
"""
import json
import os
import signal
import subprocess
import sys
import time

import cli_common  # tools/cli_common.py, beside this script

ARGS = ["--preset", "demo", "--set", "drum.revolutions=0.02", "--set", "output.samples=10",
        "--set", "output.checkpoint_interval=0.004", "--set", "numerics.time_step=5e-5",
        "--set", "output.vtk_interval=0.005", "--set", "material.c_n=2e3",
        # the cell-level solve at the loose numerics (cheap); stop_rigid covers rigid fragments
        "--set", "numerics.fragments=cells", "--set", "numerics.tolerance=1e-3",
        "--set", "numerics.max_iterations=200"]
STEPS = 277  # 0.02 revolutions of the demo drum at h = 5e-5 s
SCENARIOS = ["reference", "stop", "sigint", "crash", "crash_in_write", "kill9", "mismatch", "stop_rigid"]
RIGID = ["--set", "numerics.fragments=rigid"]  # the stop_rigid scenario: rigid fragments, own reference


def run(mill, out, *extra, expect):
    p = subprocess.run([mill, *ARGS, "--output-dir", out, *extra], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    if p.returncode != expect:
        sys.exit(f"FAIL: {' '.join(extra) or 'run'} in {out} exited {p.returncode}, expected {expect}\n"
                 f"{p.stderr[-3000:]}")
    return p


def read(path):
    with open(path, "rb") as f:
        return f.read()


def summary(out):
    s = json.loads(read(os.path.join(out, "summary.json")))
    s.pop("wall_seconds", None)
    return s


def reference(mill, work):
    a = os.path.join(work, "A")
    if not os.path.exists(os.path.join(a, "summary.json")):
        run(mill, a, expect=0)
    return a


def compare(a, b, what):
    for name in ("timeseries.csv", "breakage_events.csv"):
        if read(os.path.join(a, name)) != read(os.path.join(b, name)):
            sys.exit(f"FAIL ({what}): {name} of the resumed run differs from the uninterrupted run's")
    frames = sorted(os.listdir(os.path.join(a, "frames")))
    if frames != sorted(os.listdir(os.path.join(b, "frames"))):
        sys.exit(f"FAIL ({what}): the frames/ folders list different files")
    for name in ["run.pvd"] + [os.path.join("frames", f) for f in frames]:
        if read(os.path.join(a, name)) != read(os.path.join(b, name)):
            sys.exit(f"FAIL ({what}): {name} of the resumed run differs from the uninterrupted run's")
    if summary(a) != summary(b):
        sys.exit(f"FAIL ({what}): summary.json differs: {summary(a)} vs {summary(b)}")
    leftovers = [f for f in os.listdir(b) if f.startswith("checkpoint.bin.tmp")]
    if leftovers:
        sys.exit(f"FAIL ({what}): temporaries left in {b}: {leftovers}")
    events = read(os.path.join(a, "breakage_events.csv")).count(b"\n") - 1
    print(f"ok ({what}): resumed run identical to the uninterrupted one ({events} breakage events)")


def signal_run(mill, b, sig):
    """Starts a run, sends `sig` once checkpoint.bin exists; returns its exit code (None: ended first)."""
    ck = os.path.join(b, "checkpoint.bin")
    p = subprocess.Popen([mill, *ARGS, "--output-dir", b], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    while p.poll() is None and not os.path.exists(ck):
        time.sleep(0.005)
    if p.poll() is not None:
        return None
    p.send_signal(sig)
    p.communicate()
    return p.returncode


def main():
    parser = cli_common.parser(__doc__, prog="check_resume.py")
    cli_common.add_program(parser, "the cdbcm-mill binary")
    parser.add_argument("work", metavar="WORK_DIR", help="folder of the runs (run A is reused)")
    parser.add_argument("scenario", metavar="SCENARIO", choices=SCENARIOS, help="one of: " + ", ".join(SCENARIOS))
    args = parser.parse_args()
    mill, work, scenario = args.program, args.work, args.scenario
    os.makedirs(work, exist_ok=True)
    if scenario == "reference":  # always fresh: an A left by an older build would mislead
        subprocess.run(["rm", "-rf", os.path.join(work, "A")], check=True)
    if scenario == "stop_rigid":  # locks, unlocks and fragment poses must survive a restart too
        a = os.path.join(work, "A_rigid")
        b = os.path.join(work, scenario)
        subprocess.run(["rm", "-rf", a, b], check=True)
        run(mill, a, *RIGID, expect=0)
        run(mill, b, *RIGID, "--stop-after-steps", "130", expect=130)
        run(mill, b, *RIGID, "--resume", expect=0)
        compare(a, b, scenario)
        return
    a = reference(mill, work)
    if scenario == "reference":
        print("ok (reference): uninterrupted run in", a)
        return
    b = os.path.join(work, scenario)
    subprocess.run(["rm", "-rf", b], check=True)
    if scenario == "stop":
        run(mill, b, "--stop-after-steps", "130", expect=130)
        if json.loads(read(os.path.join(b, "summary.json")))["completed"]:
            sys.exit("FAIL: the stopped run says completed")
        run(mill, b, "--resume", expect=0)
    elif scenario == "sigint":
        code = signal_run(mill, b, signal.SIGINT)
        if code is None:
            print("note: the run ended before the signal; resuming a finished run")
        elif code != 130:
            sys.exit(f"FAIL: after SIGINT the run exited {code}, expected 130")
        run(mill, b, "--resume", expect=0)
    elif scenario == "crash":
        run(mill, b, "--crash-after-steps", "200", expect=137)
        run(mill, b, "--resume", expect=0)
    elif scenario == "crash_in_write":
        run(mill, b, "--crash-during-checkpoint", "2", expect=137)
        if not [f for f in os.listdir(b) if f.startswith("checkpoint.bin.tmp")]:
            sys.exit("FAIL: the crash in the checkpoint write left no partial temporary")
        run(mill, b, "--resume", expect=0)
    elif scenario == "kill9":
        code = signal_run(mill, b, signal.SIGKILL)
        if code is None:
            print("note: the run ended before the signal; resuming a finished run")
        elif code != -signal.SIGKILL:
            sys.exit(f"FAIL: after SIGKILL the run exited {code}")
        run(mill, b, "--resume", expect=0)
    elif scenario == "mismatch":
        run(mill, b, "--stop-after-steps", "100", expect=130)
        p = run(mill, b, "--resume", "--set", "seed=12345", expect=2)
        if "another config" not in p.stderr:
            sys.exit(f"FAIL: a resume with another config was not refused clearly:\n{p.stderr}")
        p = run(mill, os.path.join(work, "nothing_here"), "--resume", expect=2)
        if "no checkpoint" not in p.stderr:
            sys.exit(f"FAIL: a resume without checkpoint was not refused clearly:\n{p.stderr}")
        print("ok (mismatch): another config and a missing checkpoint are refused")
        return
    else:
        sys.exit(f"unknown scenario {scenario}")
    compare(a, b, scenario)


if __name__ == "__main__":
    main()
