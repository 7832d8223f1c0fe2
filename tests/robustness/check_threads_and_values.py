#!/usr/bin/env python3
"""Robust under the conditions of a shared cluster: more threads than cores, and bad values.

* Asking for more threads than the CPUs this process may use (4 and 8 here, on its affinity mask)
  gives one warning and runs on those CPUs, with the same bits as one thread.
* With --oversubscribe the threads really run: 4 and 8 threads on 2 CPUs, and 64 threads on 64
  disks, finish using CPU time within a few times that of one thread (the barrier sleeps rather
  than spin: before, 4 threads took 14 times the CPU time, 8 threads 40 times), with the same bits.
* Every invalid value reads alike, whichever layer checks it: one line
  "dem-sim: error: KEY = VALUE: must ...", exit 2, no output file.

Usage: check_threads_and_values.py BUILD_DIR [--workdir DIR]
"""
import os
import re
import resource
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

# CPU time (user + system) an oversubscribed run may take, as a multiple of one thread's, plus a
# fixed allowance for starting the threads.
CPU_FACTOR, CPU_ALLOWANCE = 6.0, 0.5


def timed(cmd):
    """A run and the CPU seconds (user + system) its process used."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def state(path):
    """Every frame and checkpoint dataset of a run file, as arrays (the trajectory's bits)."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.startswith(("particles", "checkpoints", "observables")):
                out[name] = obj[()]
        f.visititems(visit)
    return out


def same_bits(a, b):
    return a.keys() == b.keys() and all(
        np.array_equal(a[k].view(np.uint8) if a[k].dtype.kind == "f" else a[k],
                       b[k].view(np.uint8) if b[k].dtype.kind == "f" else b[k]) for k in a)


def main():
    t = setup(__doc__, "threads and values")
    sim, export, check = t.sim, t.export, t.check
    cpus = len(os.sched_getaffinity(0))

    def prepared(n, name):
        run([sim, "-q", "--N", str(n), "--phi", "0.78", "--relax-ke", "1e-5", "--steps", "0",
             "--threads", "1", "--out", name + ".h5"])
        run([export, name + ".h5", "--format", "lammps-data", "--out", name + ".data"])
        return name + ".data"

    def shear(data, threads, out, steps, extra=()):
        return timed([sim, "-q", "--from-lammps", data, "--shear-rate", "1e-3", "--steps", str(steps),
                      "--sample-interval", "500", "--threads", str(threads), "--out", out] + list(extra))

    data = prepared(1024, "n1024")
    (one, one_cpu) = shear(data, 1, "one.h5", 10000)
    check(one.returncode == 0, "one thread runs")
    reference = state("one.h5")

    for threads in (4, 8):
        r, _ = shear(data, threads, f"cut{threads}.h5", 10000)
        warnings = [l for l in r.stderr.splitlines() if "warning" in l]
        with h5py.File(f"cut{threads}.h5", "r") as f:
            ran = int(f["parameters"].attrs["threads"])
        check(r.returncode == 0 and len(warnings) == 1 and f"threads = {threads}" in warnings[0]
              and ran == min(threads, cpus),
              f"--threads {threads} on {cpus} CPUs: one warning, runs {min(threads, cpus)}: {warnings}")
        check(same_bits(reference, state(f"cut{threads}.h5")), f"... with the bits of one thread")

    for threads in (4, 8):
        if threads <= cpus:
            continue
        r, cpu = shear(data, threads, f"over{threads}.h5", 10000, ["--oversubscribe"])
        bound = CPU_FACTOR * one_cpu + CPU_ALLOWANCE
        check(r.returncode == 0 and cpu <= bound,
              f"{threads} threads on {cpus} CPUs (--oversubscribe) finish in {cpu:.2f} CPU s "
              f"(one thread {one_cpu:.2f} s; bound {bound:.2f})")
        check(same_bits(reference, state(f"over{threads}.h5")), f"... with the bits of one thread")

    small = prepared(64, "n64")
    one64, one64_cpu = shear(small, 1, "one64.h5", 10000)
    r, cpu = shear(small, 64, "over64.h5", 10000, ["--oversubscribe"])
    bound = CPU_FACTOR * one64_cpu + 4 * CPU_ALLOWANCE  # 64 threads to start, at every sample
    check(one64.returncode == 0 and r.returncode == 0 and cpu <= bound,
          f"64 threads on 64 disks finish in {cpu:.2f} CPU s (one thread {one64_cpu:.2f}; bound {bound:.2f})")
    check(same_bits(state("one64.h5"), state("over64.h5")), "... with the bits of one thread")

    # Bad values: KEY = VALUE: must ..., exit 2, from whichever layer checks them.
    bad = {
        "phi nan": (["--phi", "nan"], "phi", "nan"),
        "negative friction": (["--mu", "-1"], "mu", "-1"),
        "friction without a spring": (["--kt", "0"], "kt", "0"),
        "attraction too long": (["--attraction", "0.6"], "attraction", "0.6"),
        "N beyond the index type": (["--N", "1000000000000"], "N", "1000000000000"),
        "N beyond the memory": (["--N", "1000000000"], "N", "1000000000"),
        "not a number": (["--dt", "fast"], "dt", "fast"),
        "not an integer": (["--steps", "1.5"], "steps", "1.5"),
        "negative threads": (["--threads", "-1"], "threads", "-1"),
        "zero rate with a strain target": (["--shear-rate", "0"], "shear-rate", "0"),
    }
    for name, (extra, key, value) in bad.items():
        out = f"bad-{name.replace(' ', '-')}.h5"
        r = run([sim, "-q", "--out", out] + extra)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        pattern = rf"^dem-sim: error: {re.escape(key)} = {re.escape(value)}: must "
        check(r.returncode == 2 and len(lines) == 1 and re.match(pattern, lines[0])
              and not os.path.exists(out), f"{name}: exit 2, '{key} = {value}: must ...': {lines[:1]}")
    with open("bad.cfg", "w") as f:
        f.write("N = 64\nmu = -2\n")
    r = run([sim, "bad.cfg", "-q", "--out", "bad-scene.h5"])
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    check(r.returncode == 2 and len(lines) == 1 and "mu = -2: must " in lines[0],
          f"a bad value in a scene file reads alike: {lines[:1]}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
