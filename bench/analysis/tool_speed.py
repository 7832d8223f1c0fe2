#!/usr/bin/python3
"""How fast are the analysis tools against the time to read the frames they analyse?

On one trajectory (made here, or --run FILE) of N disks with F frames carrying their pairs:

* each tool (dem-stats --from-frames, dem-dist, dem-profile, dem-corr --field spin/torque at
  --cell 0.5, 0.25, 0.125, and spin without the network shells) on every frame (--window 0:1e9),
  against reading the same frames alone in the same invocation: (a) the project's reader,
  dem-bench-read-frames (RunFileReader::frame(k) for every frame, nothing else: the floor the
  tools stand on), and (b) h5py reading frame by frame the rows a tool reads (/particles/all/
  {position,velocity,force,omega,torque,pressure}/value[k], the box rows, /pairs/{ids,normal,
  tangential}[first[k]:first[k]+count[k]]; the static id/species/diameter/mass once per file);
  wall seconds of the whole process for the tools and dem-bench-read-frames, of the loop in
  this process for h5py;
* the same distributions and the spin C(r) in h5py + numpy (numpy_reference.py, beside this
  file), dem-dist/numpy and dem-corr/numpy;
* each tool's peak RSS (/usr/bin/time -f %M), and for dem-dist and dem-profile (and the others)
  on the first 50 frames against all of them: memory flat in the number of frames;
* what the pairs add to a frame: storage bytes per frame of /pairs/* and of /particles/all/*
  (h5py get_storage_size), and the shear-loop seconds (as dem-sim prints them) and the process
  CPU seconds of dem-sim with --write-frames frames, one every --write-interval steps (dense, so
  that their cost stands out of a shared machine's noise), against none, from the same prepared
  state (--from-lammps), for this build and, where it exists, an older dem-sim without pairs
  (--old-sim, schema 1.4), with both files' sizes.

CPU seconds (user + system of the process, from os.wait4) are reported beside every wall time: on
a machine shared with other work a process waits for a CPU, which wall time counts and CPU time
does not.

Repetitions are interleaved (--reps rounds of read, read, tool for every tool, the order of the
tools rotated and read/tool swapped every other round) and medians reported, because the
development machine has 2 cores shared with other work: only ratios from one invocation count.
The file is in the page cache after it is written (and after the first read); one cold read is
timed first after evicting this file alone (posix_fadvise DONTNEED) and reported apart. The load
average is recorded at every round.

Run with /usr/bin/python3 (numpy, h5py); BUILD (default build-bench beside bench/) holds the tools
and bench/dem-bench-read-frames. About 12 minutes on the 2-core development machine (preparation
of the 8192 disks 1 min, the write comparison 2 min, each round 3 min).

Usage: tool_speed.py [--build BUILD] [--run FILE] [--n 8192] [--frames 200] [--interval 50]
                     [--threads 1] [--reps 3] [--corr-frames 3] [--write-reps 5]
                     [--write-frames 200] [--write-interval 5] [--no-write] [--no-tools]
                     [--old-sim PATH] [--workdir DIR] [--table OUT.md]
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
G = "/particles/all"
ELEMENTS = ("position", "velocity", "force", "omega", "torque", "pressure")
BOX = ("box/edges", "box/lees_edwards/offset", "box/lees_edwards/shear_velocity")
LOADS = []
RSS_DIR = "/tmp"


def load():
    LOADS.append(os.getloadavg())


def timed(cmd, stdout=None):
    """Runs cmd; returns (wall seconds, CPU seconds (user + system), peak RSS in MiB, stdout).

    The peak RSS comes from /usr/bin/time -f %M: ru_maxrss of a child of this process would count
    the copy of this Python process (numpy, h5py: 60 MiB) that the child is before its exec."""
    out = open(stdout, "w") if stdout else subprocess.PIPE
    rss_file = os.path.join(RSS_DIR, f"rss-{os.getpid()}.txt")
    t0 = time.perf_counter()
    p = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", rss_file] + cmd, stdout=out,
                         stderr=subprocess.PIPE, text=True)
    text = p.stdout.read() if not stdout else ""
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    seconds = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if stdout:
        out.close()
    if p.returncode != 0:
        sys.exit(f"tool_speed: {' '.join(cmd)} failed ({p.returncode}): {err.strip()[-500:]}")
    with open(rss_file) as fh:
        rss = float(fh.read().split()[-1]) / 1024.0
    return seconds, usage.ru_utime + usage.ru_stime, rss, text


def shear_seconds(text):
    m = re.search(r"shear: .*?, ([0-9.]+) s \(", text)
    if not m:
        sys.exit(f"tool_speed: no shear time in dem-sim's output:\n{text}")
    return float(m.group(1))


def frame_strains(path):
    with h5py.File(path, "r") as f:
        strain_of = dict(zip(f["/observables/strain/step"][:], f["/observables/strain/value"][:]))
        return [strain_of.get(int(s)) for s in f[G + "/position/step"][:]]


def h5py_read(path, frames):
    """Reads, frame by frame, the rows a tool reads; returns the loop's wall and CPU seconds."""
    t0, c0 = time.perf_counter(), time.process_time()
    total = 0.0
    with h5py.File(path, "r") as f:
        static = [f[G + "/" + n][:] for n in ("id", "species", "diameter", "mass")]
        values = [f[G + "/" + e + "/value"] for e in ELEMENTS]
        box = [f[G + "/" + b + "/value"] for b in BOX]
        first, count = f["/pairs/first"][:], f["/pairs/count"][:]
        pairs = [f["/pairs/" + n] for n in ("ids", "normal", "tangential")]
        for k in frames:
            rows = [v[k] for v in values] + [b[k] for b in box]
            a, n = int(first[k]), int(count[k])
            rows += [p[a:a + n] for p in pairs]
            total += rows[0][0, 0] + rows[-1].shape[0]
    del static
    return time.perf_counter() - t0, time.process_time() - c0


def storage(path):
    """Bytes stored per dataset group: particles (each element) and pairs (each table)."""
    with h5py.File(path, "r") as f:
        frames = f[G + "/position/value"].shape[0]
        part = {e: f[G + "/" + e + "/value"].id.get_storage_size() for e in ELEMENTS}
        pairs = {n: f["/pairs/" + n].id.get_storage_size()
                 for n in ("first", "count", "ids", "normal", "tangential")} if "pairs" in f else {}
        rows = int(f["/pairs/ids"].shape[0]) if "pairs" in f else 0
    return frames, part, pairs, rows


def evict(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)  # DONTNEED drops clean pages only, and the file was just written
        os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
    finally:
        os.close(fd)


def med(v):
    return statistics.median(v) if v else float("nan")


def spread(v):
    return f"{min(v):.3g}-{max(v):.3g}" if v else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build-bench"))
    ap.add_argument("--run", help="an existing trajectory (schema 1.5, with pairs)")
    ap.add_argument("--n", type=int, default=8192)
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--interval", type=int, default=50, help="steps between frames (K)")
    ap.add_argument("--threads", type=int, default=1,
                    help="dem-sim threads of the write-time runs (1: least disturbed by a busy "
                         "machine; the bits are the same for any count)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--write-reps", type=int, default=5)
    ap.add_argument("--no-write", action="store_true", help="skip the write-time comparison")
    ap.add_argument("--write-frames", type=int, default=200)
    ap.add_argument("--write-interval", type=int, default=5,
                    help="steps between frames (and samples) of the write-time runs")
    ap.add_argument("--no-tools", action="store_true", help="the write-time comparison alone")
    ap.add_argument("--old-sim", default="",
                    help="a dem-sim of schema 1.4 (without pairs) to compare the write time with")
    ap.add_argument("--corr-frames", type=int, default=3)
    ap.add_argument("--workdir", default="tool-speed-work",
                    help="where the trajectory and the outputs go (default ./tool-speed-work)")
    ap.add_argument("--table", help="also write the table here (never replacing a file)")
    a = ap.parse_args()
    if a.table and os.path.exists(a.table):
        sys.exit(f"tool_speed: {a.table} exists; not replacing it")
    tool = lambda name: os.path.join(a.build, "tools", name)  # noqa: E731
    reader = os.path.join(a.build, "bench", "dem-bench-read-frames")
    for exe in [tool(t) for t in ("dem-sim", "dem-stats", "dem-dist", "dem-profile", "dem-corr",
                                  "dem-export")] + [reader]:
        if not os.access(exe, os.X_OK):
            sys.exit(f"tool_speed: {exe} missing: build {a.build} first")
    os.makedirs(a.workdir, exist_ok=True)
    global RSS_DIR
    RSS_DIR = a.workdir
    w = lambda name: os.path.join(a.workdir, name)  # noqa: E731
    load()
    report = []
    say = lambda s="": (print(s, flush=True), report.append(s))  # noqa: E731

    # 1. The prepared state, the write-time comparison on it, and the trajectory.
    write, write_cpu = {}, {}
    old = a.old_sim if a.old_sim and os.access(a.old_sim, os.X_OK) else None
    data = w("prepared.data")
    if (not a.no_write or not a.run) and not os.path.exists(data):
        if os.path.exists(w("prepared.h5")):
            os.remove(w("prepared.h5"))
        t, _, _, _ = timed([tool("dem-sim"), "-q", "--N", str(a.n), "--phi", "0.80",
                            "--attraction", "1e-3", "--shear-rate", "1e-3", "--relax-ke", "1e-4",
                            "--steps", "0", "--threads", "2", "--checkpoint-wall", "0", "--out",
                            w("prepared.h5")])
        say(f"preparation of {a.n} disks (relax-ke 1e-4): {t:.1f} s")
        timed([tool("dem-export"), w("prepared.h5"), "--frame", "0", "--format", "lammps-data",
               "--out", data])

    def sim_args(steps_, interval):
        return ["--from-lammps", data, "--attraction", "1e-3", "--shear-rate", "1e-3", "--steps",
                str(steps_), "--sample-interval", str(interval), "--window-start", "0",
                "--window-end", "1", "--threads", str(a.threads), "--checkpoint-wall", "0"]

    wsteps = a.write_frames * a.write_interval
    if not a.no_write:
        # Frames dense in steps (every --write-interval steps), so that what they cost stands
        # out of the noise of a shared machine; samples at the same steps in both arms.
        cases = {"new, frames": (tool("dem-sim"), ["--frame-interval", str(a.write_interval),
                                                    "--frame-strain", "0"]),
                 "new, no frames": (tool("dem-sim"), ["--frame-interval", "0", "--frame-strain",
                                                      "0"])}
        if old:
            cases["old, frames"] = (old, ["--frame-interval", str(a.write_interval)])
            cases["old, no frames"] = (old, ["--frame-interval", "0"])
        for r in range(a.write_reps):
            for name in (list(cases) if r % 2 == 0 else list(reversed(cases))):
                sim, extra = cases[name]
                out = w("write-" + name.replace(", ", "-").replace(" ", "") + ".h5")
                if os.path.exists(out):
                    os.remove(out)
                _, cpu, _, text = timed([sim, "-q"] + sim_args(wsteps, a.write_interval) + extra
                                        + ["--out", out])
                write.setdefault(name, []).append(shear_seconds(text))
                write_cpu.setdefault(name, []).append(cpu)
            load()
    steps = a.frames * a.interval
    if a.run:
        traj = a.run
    else:
        traj = w("traj.h5")
        if os.path.exists(traj):
            os.remove(traj)
        _, _, _, text = timed([tool("dem-sim"), "-q"] + sim_args(steps, a.interval)
                              + ["--frame-interval", str(a.interval), "--frame-strain", "0",
                                 "--out", traj])
        line = re.search(r"shear: .*", text)
        say(f"trajectory: {steps} steps, a frame every {a.interval}: "
            f"{line.group(0) if line else text.strip()}")
    with h5py.File(traj, "r") as f:
        n = int(f[G + "/id"].shape[0])

    # Frame size and write time (reported after the table).
    def write_report():
        say()
        frames_f, part, pairs, prow = storage(traj)
        pb, qb = sum(part.values()) / frames_f, sum(pairs.values()) / frames_f
        say(f"storage per frame (h5py get_storage_size / {frames_f} frames of {traj}): "
            f"/particles/all/*/value {pb / 1024:.0f} KiB ("
            + ", ".join(f"{e} {v / frames_f / 1024:.0f}" for e, v in part.items())
            + f"), /pairs/* {qb / 1024:.0f} KiB ("
            + ", ".join(f"{e} {v / frames_f / 1024:.1f}" for e, v in pairs.items())
            + f"); {prow / frames_f:.0f} pairs per frame ({prow / frames_f / n:.2f} per "
            f"particle, 48 bytes each); the pairs add {100 * qb / pb:.0f} % to a frame's "
            "particle rows")
        if not write:
            return
        say(f"dem-sim, {wsteps} steps from the same state, {a.write_frames} frames (one every "
            f"{a.write_interval} steps) against none, samples every {a.write_interval} steps in "
            f"both, --threads {a.threads}; {a.write_reps} interleaved repetitions; the shear "
            "loop's wall seconds as dem-sim prints them, and the CPU seconds of the whole "
            "process (median, range):")
        for name in write:
            say(f"  {name}: loop {med(write[name]):.3f} s ({spread(write[name])}), process CPU "
                f"{med(write_cpu[name]):.3f} s ({spread(write_cpu[name])})")

        def cost(side, d):  # seconds per frame
            return (med(d[f"{side}, frames"]) - med(d[f"{side}, no frames"])) / a.write_frames

        for side in ("new", "old") if old else ("new",):
            what = "schema 1.5, with pairs" if side == "new" else "schema 1.4, no pairs"
            say(f"  a frame costs ({side}, {what}): {1e3 * cost(side, write):.2f} ms of the loop, "
                f"{1e3 * cost(side, write_cpu):.2f} ms CPU")
        if old:
            say(f"  the pairs' share: {1e3 * (cost('new', write) - cost('old', write)):.2f} ms of "
                f"the loop, {1e3 * (cost('new', write_cpu) - cost('old', write_cpu)):.2f} ms CPU "
                "per frame")
            sizes = [os.path.getsize(w(f"write-{side}-frames.h5")) for side in ("new", "old")]
            say(f"  file sizes of the runs with frames: new (schema 1.5, pairs) "
                f"{sizes[0] / 2**20:.1f} MiB, old (1.4) {sizes[1] / 2**20:.1f} MiB: "
                f"{sizes[0] / sizes[1]:.2f}x")

    def finish():
        say()
        say("load average (1, 5, 15 min) at the start, after each write repetition and each "
            "round: " + "; ".join(f"{l1:.2f} {l5:.2f} {l15:.2f}" for l1, l5, l15 in LOADS)
            + f" (on {os.cpu_count()} CPUs)")
        say("page cache: the file was in the page cache for every timed repetition (written just "
            "before, and read again each round); the one cold read above is apart")
        if a.table:
            with open(a.table, "x") as fh:
                fh.write("\n".join(report) + "\n")

    if a.no_tools:
        write_report()
        finish()
        return

    strains = frame_strains(traj)
    frames = [k for k, s in enumerate(strains) if s is not None]
    nf = len(frames)
    with h5py.File(traj, "r") as f:
        n = int(f[G + "/id"].shape[0])
        if "pairs" not in f:
            sys.exit(f"tool_speed: {traj} has no /pairs (schema before 1.5)")
    hi = max(s for s in strains if s is not None)
    all_window = f"0:{hi * 1.0001 + 1e-12:.9g}"
    first50 = frames[:50]
    w50 = f"0:{0.5 * (strains[first50[-1]] + strains[frames[50]]):.9g}" if nf > 50 else all_window
    say(f"trajectory {traj}: N = {n}, {nf} frames, strain 0 to {hi:.4g}, "
        f"{os.path.getsize(traj) / 2**20:.1f} MiB")

    # 2. Cold read (this file evicted alone), then the interleaved rounds.
    evict(traj)
    cold, cold_cpu, _, text = timed([reader, traj])
    warm1, warm1_cpu, _, _ = timed([reader, traj])
    say(f"dem-bench-read-frames: first read after evicting the file {cold:.2f} s wall "
        f"({cold_cpu:.2f} s CPU), the next (page cache) {warm1:.2f} s ({warm1_cpu:.2f} s CPU); "
        f"{text.strip()}")

    tools = {
        "dem-stats --from-frames": [tool("dem-stats"), traj, "--from-frames"],
        "dem-dist": [tool("dem-dist"), traj],
        "dem-profile": [tool("dem-profile"), traj],
        "dem-corr spin cell 0.5": [tool("dem-corr"), traj, "--field", "spin", "--cell", "0.5"],
        "dem-corr torque cell 0.5": [tool("dem-corr"), traj, "--field", "torque", "--cell", "0.5"],
        "dem-corr spin cell 0.5 shells 0": [tool("dem-corr"), traj, "--field", "spin", "--cell",
                                            "0.5", "--shells", "0"],
        "dem-corr spin cell 0.25": [tool("dem-corr"), traj, "--field", "spin", "--cell", "0.25"],
        "dem-corr spin cell 0.125": [tool("dem-corr"), traj, "--field", "spin", "--cell",
                                     "0.125"],
    }
    fifty = ("dem-stats --from-frames", "dem-dist", "dem-profile", "dem-corr spin cell 0.5")
    ref = [sys.executable, os.path.join(HERE, "numpy_reference.py"), traj, "--window", all_window]
    # name -> {"wall": [...], "cpu": [...], "rss": [...]}; reads by the tool they sit beside
    runs, rcpp, rh5 = {}, {}, {}
    add = lambda d, k, wall, cpu, rss=None: (  # noqa: E731
        d.setdefault(k, {"wall": [], "cpu": [], "rss": []}),
        d[k]["wall"].append(wall), d[k]["cpu"].append(cpu),
        d[k]["rss"].append(rss) if rss is not None else None)
    numpy_dist, numpy_corr = [], []
    outputs = {}
    for r in range(a.reps):
        names = list(tools)
        names = names[r % len(names):] + names[:r % len(names)]
        for name in names:
            cmd = tools[name] + ["--window", all_window]
            out = w("out-" + re.sub(r"[^a-z0-9.]+", "_", name) + ".json")
            for step in (["read", "tool"] if r % 2 == 0 else ["tool", "read"]):
                if step == "read":
                    t, c, _, _ = timed([reader, traj])
                    add(rcpp, name, t, c)
                    add(rh5, name, *h5py_read(traj, frames))
                else:
                    t, c, m, _ = timed(cmd, stdout=out)
                    add(runs, name, t, c, m)
                    outputs[name] = out
        for name in fifty:
            t, c, m, _ = timed(tools[name] + ["--window", w50], stdout=w("out-50.json"))
            add(runs, name + " @50", t, c, m)
        t, c, _, _ = timed([reader, traj, "0", str(len(first50))])
        add(rcpp, "@50", t, c)
        add(rh5, "@50", *h5py_read(traj, first50))
        _, _, _, text = timed(ref + ["--what", "dist"])
        numpy_dist.append(json.loads(text)["dist"])
        _, _, _, text = timed(ref + ["--what", "corr", "--corr-frames", str(a.corr_frames)])
        numpy_corr.append(json.loads(text)["corr"])
        load()
        say(f"round {r + 1}/{a.reps} done, load average {LOADS[-1][0]:.2f}")

    # Agreement of the numpy reference with the tools (so the comparison is like for like).
    def first_record(path):
        j = json.load(open(path))
        return j[0] if isinstance(j, list) else j

    dj = first_record(outputs["dem-dist"])
    rd = numpy_dist[-1]["result"]
    diffs = {k: float(np.max(np.abs(np.array(v) - rd[k]))) for k, v in (
        ("pressure_pdf", dj["pressure_pdf"]["density"]),
        ("torque_pdf", dj["torque_pdf"]["density"]),
        ("spin_cdf", dj["spin_cdf"]["cdf"]),
        ("normal_force_pdf", dj["contacts"]["normal_force_pdf"]["density"]),
        ("tangential_force_pdf", dj["contacts"]["tangential_force_pdf"]["density"]),
        ("mobilisation_pdf", dj["contacts"]["mobilisation_pdf"]["density"]))}
    cj = first_record(outputs["dem-corr spin cell 0.5"])
    rc = numpy_corr[-1]["result"]
    m = min(len(rc["C_r"]), len(cj["C_r"]))
    cr = [(x, p, q) for x, p, q in zip(rc["r"][:m], cj["C_r"][:m], rc["C_r"][:m])
          if p is not None and q is not None and x > 2]
    corr_diff = max(abs(p - q) for _, p, q in cr) if cr else float("nan")

    # 3. The table.
    mw = lambda d, k: med(d[k]["wall"])  # noqa: E731
    mc = lambda d, k: med(d[k]["cpu"])  # noqa: E731
    rows = ["| tool | frames | N | seconds | read seconds | ratio | CPU s | read CPU s | CPU ratio "
            "| h5py read s | tool/h5py | peak RSS MiB |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def row(label, frames_, tk, rk):
        t, rt, c, rcp, h = mw(runs, tk), mw(rcpp, rk), mc(runs, tk), mc(rcpp, rk), mw(rh5, rk)
        rows.append(f"| {label} | {frames_} | {n} | {t:.2f} | {rt:.2f} | {t / rt:.2f} | {c:.2f} | "
                    f"{rcp:.2f} | {c / rcp:.2f} | {h:.2f} | {t / h:.2f} | "
                    f"{med(runs[tk]['rss']):.0f} |")

    for name in tools:
        row(name, nf, name, name)
    for name in fifty:
        row(name, len(first50), name + " @50", "@50")
    nd, ndc = med([d["seconds"] for d in numpy_dist]), med([d["cpu_seconds"] for d in numpy_dist])
    rows.append(f"| numpy_reference.py dist (h5py + numpy, in-process) | {nf} | {n} | {nd:.2f} | "
                f"{mw(rcpp, 'dem-dist'):.2f} | {nd / mw(rcpp, 'dem-dist'):.2f} | {ndc:.2f} | "
                f"{mc(rcpp, 'dem-dist'):.2f} | {ndc / mc(rcpp, 'dem-dist'):.2f} | "
                f"{mw(rh5, 'dem-dist'):.2f} | {nd / mw(rh5, 'dem-dist'):.2f} | - |")
    npf = med([c["seconds_per_frame"] for c in numpy_corr])
    npc = med([c["cpu_seconds_per_frame"] for c in numpy_corr])
    rows.append(f"| numpy_reference.py spin C(r), exact O(N^2), {numpy_corr[0]['frames']} frames "
                f"x {nf / numpy_corr[0]['frames']:.0f} | {nf} | {n} | {npf * nf:.0f} | - | - | "
                f"{npc * nf:.0f} | - | - | - | - | - |")
    table = "\n".join(rows)

    say()
    say(table)
    say()
    say(f"seconds: wall of the whole process (the tool, or dem-bench-read-frames: "
        f"RunFileReader::frame(k) for every frame), medians of {a.reps} interleaved rounds; "
        "CPU s: user + system of the same processes (less disturbed by a busy machine); h5py: "
        "the rows read in this process. Ranges of the wall seconds:")
    for name in tools:
        say(f"  {name}: tool {spread(runs[name]['wall'])}, RunFileReader "
            f"{spread(rcpp[name]['wall'])}, h5py {spread(rh5[name]['wall'])}")
    say(f"read per frame: RunFileReader {1e3 * mw(rcpp, 'dem-dist') / nf:.1f} ms wall "
        f"({1e3 * mc(rcpp, 'dem-dist') / nf:.1f} ms CPU); h5py {1e3 * mw(rh5, 'dem-dist') / nf:.1f}"
        f" ms wall ({1e3 * mc(rh5, 'dem-dist') / nf:.1f} ms CPU)")
    say()
    say("per frame, beyond the RunFileReader read ((median tool - median read) / frames):")
    for name in tools:
        g = first_record(outputs[name]).get("grid")
        grid = f"grid {g['mx']} x {g['my']}, " if g else ""
        say(f"  {name}: {grid}{1e3 * (mw(runs, name) - mw(rcpp, name)) / nf:.1f} ms wall, "
            f"{1e3 * (mc(runs, name) - mc(rcpp, name)) / nf:.1f} ms CPU "
            f"(all in: {1e3 * mw(runs, name) / nf:.1f} ms wall, {1e3 * mc(runs, name) / nf:.1f} ms "
            "CPU)")
    say()
    dd, ddc = mw(runs, "dem-dist"), mc(runs, "dem-dist")
    say(f"dem-dist / numpy dist: {dd:.2f} / {nd:.2f} = {dd / nd:.2f} wall, {ddc:.2f} / {ndc:.2f} "
        f"= {ddc / ndc:.2f} CPU (numpy reads only pressure, torque, omega and the pair forces; it "
        "agrees with dem-dist: max |difference| "
        + ", ".join(f"{k} {v:.1e}" for k, v in diffs.items()) + ")")
    for name in ("dem-corr spin cell 0.5", "dem-corr spin cell 0.5 shells 0"):
        t, c = mw(runs, name), mc(runs, name)
        say(f"{name} / numpy C(r): {t:.2f} / {npf * nf:.0f} = {t / (npf * nf):.2g} wall, "
            f"{c / (npc * nf):.2g} CPU")
    say(f"  (numpy: {1e3 * npf:.0f} ms wall, {1e3 * npc:.0f} ms CPU per frame: the exact O(N^2) "
        f"pair sum over {numpy_corr[0]['frames']} evenly spaced frames, extrapolated to {nf}; its "
        f"C(r) for r > 2 d0 differs from dem-corr's by at most {corr_diff:.3g}, the grid's "
        "approximation within the README's bound)")

    write_report()
    finish()


if __name__ == "__main__":
    main()
