#!/usr/bin/python3
"""What oversubscription costs: the same run with as many threads as the process has CPUs, and
with 2 and 4 times as many (--oversubscribe), interleaved, on this machine.

N disks at phi 0.80, dry, rate 1e-4, from one LAMMPS data file made by this build; shear-loop
seconds, the median of the repetitions, and each oversubscribed run's time over the run on the
CPUs it has (the same repetition). Prints a Markdown table.

Usage: oversubscription.py BUILD [--n 8192] [--steps 2000] [--reps 3] [--workdir DIR]
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"oversubscription: {' '.join(cmd)} failed: {r.stderr.strip()}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--n", type=int, default=8192)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--workdir", default="oversubscription")
    a = ap.parse_args()
    sim = os.path.join(a.build, "tools", "dem-sim")
    export = os.path.join(a.build, "tools", "dem-export")
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    prepared, data = (os.path.join(a.workdir, x) for x in ("prepared.h5", "prepared.data"))
    run([sim, "-q", "--N", str(a.n), "--phi", "0.80", "--relax-ke", "1e-6", "--steps", "0",
         "--out", prepared])
    run([export, prepared, "--format", "lammps-data", "--out", data])
    cpus = len(os.sched_getaffinity(0))
    counts = [cpus, 2 * cpus, 4 * cpus]
    seconds = {t: [] for t in counts}
    for rep in range(a.reps):
        for t in (counts if rep % 2 == 0 else counts[::-1]):
            out = os.path.join(a.workdir, f"run-{t}.h5")
            if os.path.exists(out):
                os.remove(out)
            text = run([sim, "-q", "--oversubscribe", "--from-lammps", data, "--shear-rate", "1e-4",
                        "--steps", str(a.steps), "--checkpoint-wall", "0", "--threads", str(t),
                        "--out", out])
            seconds[t].append(float(re.search(r"shear: .*?, ([0-9.]+) s \(", text).group(1)))
    print(f"N = {a.n}, {a.steps} steps, rate 1e-4, dry; {cpus} CPUs; median of {a.reps}\n")
    print("| threads | on the CPUs | shear-loop seconds | over the run on the CPUs it has |")
    print("|---|---|---|---|")
    for t in counts:
        ratio = statistics.median(x / y for x, y in zip(seconds[t], seconds[cpus]))
        print(f"| {t} | {t // cpus}x | {statistics.median(seconds[t]):.3f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
