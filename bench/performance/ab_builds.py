#!/usr/bin/python3
"""Is one build as fast as another? The speed check every refactor must pass.

Both builds' dem-sim shear the same relaxed state (a LAMMPS data file, made once by the new
build: N disks at phi 0.80, dry, rate 1e-4, the benchmark's main case) for the same steps, one
thread and two, interleaved A B A B ... so that the machine's slow and fast phases fall on both
alike. One-thread runs are pinned to one CPU, the CPUs in turn (as bench/performance/benchmark.py
does), and each pair runs on the same CPU. Printed: each pair's shear-loop seconds and the median
and range of new/old, by thread count.

Usage: ab_builds.py OLD_BUILD NEW_BUILD [--n 8192] [--steps 4000] [--reps 7] [--workdir DIR]
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys


def run(cmd, cpu=None):
    pin = None if cpu is None else (lambda: os.sched_setaffinity(0, {cpu}))
    r = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=pin)
    if r.returncode != 0:
        sys.exit(f"ab_builds: {' '.join(cmd)} failed: {r.stderr.strip()}")
    return r.stdout


def loop_seconds(sim, data, steps, threads, out, cpu):
    if os.path.exists(out):
        os.remove(out)
    text = run([sim, "-q", "--from-lammps", data, "--shear-rate", "1e-4", "--steps", str(steps),
                "--sample-interval", "1000", "--checkpoint-wall", "0", "--threads", str(threads),
                "--out", out], cpu)
    return float(re.search(r"shear: .*?, ([0-9.]+) s \(", text).group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old_build")
    ap.add_argument("new_build")
    ap.add_argument("--n", type=int, default=8192)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--workdir", default="ab-builds")
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    sims = {side: os.path.join(b, "tools", "dem-sim")
            for side, b in (("old", a.old_build), ("new", a.new_build))}
    export = os.path.join(a.new_build, "tools", "dem-export")
    prepared = os.path.join(a.workdir, "prepared.h5")
    data = os.path.join(a.workdir, "prepared.data")
    run([sims["new"], "-q", "--N", str(a.n), "--phi", "0.80", "--relax-ke", "1e-6", "--steps", "0",
         "--out", prepared])
    run([export, prepared, "--format", "lammps-data", "--out", data])
    cpus = sorted(os.sched_getaffinity(0))
    ratios = {1: [], 2: []}
    print(f"N = {a.n}, {a.steps} steps, rate 1e-4, dry; shear-loop seconds old / new")
    for k in range(a.reps):
        for threads in (1, 2):
            cpu = cpus[k % len(cpus)] if threads == 1 else None
            order = ("old", "new") if k % 2 == 0 else ("new", "old")
            t = {side: loop_seconds(sims[side], data, a.steps, threads,
                                    os.path.join(a.workdir, side + ".h5"), cpu) for side in order}
            ratios[threads].append(t["new"] / t["old"])
            where = f"cpu {cpu}" if cpu is not None else "unpinned"
            print(f"  rep {k} threads {threads} ({where}): {t['old']:.3f} / {t['new']:.3f}"
                  f" = new/old {t['new'] / t['old']:.3f}")
    for threads, r in ratios.items():
        print(f"threads {threads}: new/old median {statistics.median(r):.3f} "
              f"(range {min(r):.3f} to {max(r):.3f}, {len(r)} pairs)")


if __name__ == "__main__":
    main()
