#!/usr/bin/env python3
"""dem-sim against stock LAMMPS on the paper's system, side by side in one invocation.

One relaxed configuration per packing fraction is prepared by dem-sim and exported as a LAMMPS
data file; LAMMPS (../shared/peers/lammps-fromdata.in: pair gran/hooke/history, fix nve/sphere
disc, fix deform remap v) and dem-sim --from-lammps then run the same file for the same steps,
in interleaved repetitions. Reported: particle-steps per second from the loop time (LAMMPS "Loop
time"; dem-sim's shear-loop time, both without start-up) and from the whole process, and their
ratio. LAMMPS has no cohesion, so cohesive dem-sim runs are compared with the dry LAMMPS run
of the same file. A scaling table (dem-sim alone, N from 1024 to 524288 by tiling relaxed
configurations) gives cost per particle-step and peak memory per particle.

Usage: benchmark.py BUILD_DIR [--quick] [--reps R] [--steps S] [--out docs/performance.md]
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PEER = os.path.normpath(os.path.join(ROOT, "..", "shared", "peers", "lammps-fromdata.in"))


def run(cmd, env=None):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}\n{r.stdout[-1500:]}\n{r.stderr[-1500:]}")
    return r.stdout + r.stderr, wall


def peak_rss_kib(cmd):
    r = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}\n{r.stderr[-1500:]}")
    return int(r.stderr.strip().splitlines()[-1])


def lammps(data, rate, steps, ranks):
    cmd = ["lmp", "-in", PEER, "-var", "data", data, "-var", "rate", str(rate), "-var", "steps", str(steps),
           "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    out, wall = run(cmd, env=dict(os.environ, OMP_NUM_THREADS="1"))
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", out).group(1))
    return loop, wall


def demsim(sim, data, rate, steps, threads, attraction, work):
    out_file = os.path.join(work, "bench-run.h5")
    if os.path.exists(out_file):
        os.remove(out_file)
    cmd = [sim, "--from-lammps", data, "--shear-rate", str(rate), "--steps", str(steps), "--threads", str(threads),
           "--attraction", str(attraction), "--sample-interval", str(steps), "--checkpoint-wall", "0",
           "--out", out_file]
    out, wall = run(cmd)
    loop = float(re.search(r"shear: .*?, ([0-9.]+) s \(", out).group(1))
    return loop, wall


def tile(src, dst, k):
    """A k x k tiling of a relaxed periodic configuration (zero tilt) as a new data file."""
    with open(src) as f:
        lines = f.read().splitlines()
    a, v = lines.index("Atoms # sphere"), lines.index("Velocities")
    atoms = [l.split() for l in lines[a + 1:v] if l.strip()]
    vels = [l.split() for l in lines[v + 1:] if l.strip()]
    bound = lambda key: [float(x) for x in next(l for l in lines if l.endswith(key)).split()[:2]]
    (x0, x1), (y0, y1) = bound("xlo xhi"), bound("ylo yhi")
    lx, ly, n = x1 - x0, y1 - y0, len(atoms)
    out = [f"tiled {k}x{k} from {os.path.basename(src)}", "", f"{n * k * k} atoms", "2 atom types", "",
           f"{x0!r} {x0 + k * lx!r} xlo xhi", f"{y0!r} {y0 + k * ly!r} ylo yhi", "-0.5 0.5 zlo zhi",
           "0 0 0 xy xz yz", "", "Atoms # sphere", ""]
    vel_out = []
    for ty in range(k):
        for tx in range(k):
            base = (ty * k + tx) * n
            for r in atoms:
                out.append(f"{int(r[0]) + base} {r[1]} {r[2]} {r[3]} {float(r[4]) + tx * lx!r} {float(r[5]) + ty * ly!r} 0 0 0 0")
            for r in vels:
                vel_out.append(f"{int(r[0]) + base} " + " ".join(r[1:]))
    with open(dst, "w") as f:
        f.write("\n".join(out + ["", "Velocities", ""] + vel_out) + "\n")


WHERE_THE_TIME_GOES = """
Where the time goes: the pair loop is about 95 % of a step. On steps without a sample each pair
is evaluated once, and its result and exact negation are written to both particles' rows, which
are then summed in canonical order: the same bits as evaluating every pair from both sides
(tested), at half the arithmetic. The preparation numbers particles in spatial order, so rows and
their partners sit close in memory and each thread's half of the system meets the other's only at
a seam; a data file in random order runs about as fast on one thread but gains much less from the
second. Particles drift from that order during long runs (no re-sorting yet), and the largest
systems pay for it in cache misses. A vectorised (AVX-512, slot-major) form of the same arithmetic
was built and proven bit-identical, but ran slower on this machine and was not kept.
"""


def targets_section(rows, scaling):
    """How the measured rows stand against the targets of the performance issue."""
    def find(phi, rate, a, threads):
        return next((r for r in rows if r["phi"] == phi and r["rate"] == rate and r["a"] == a and r["threads"] == threads), None)
    lines = ["## Against the targets", ""]
    one = find(0.80, 1e-4, 0.0, 1)
    two = find(0.80, 1e-4, 0.0, 2)
    coh = find(0.80, 1e-4, 1e-3, 1)
    if one:
        lines.append(f"- single thread, dry, phi 0.80: {one['ours_loop'] / one['lmp_loop']:.2f} x LAMMPS (target 4, aim 6)")
    if one and two:
        lines.append(f"- two threads over one: {two['ours_loop'] / one['ours_loop']:.2f} (target 1.7, aim 1.9); LAMMPS's two "
                     f"ranks: {two['lmp_loop'] / one['lmp_loop']:.2f}")
    if one and coh:
        lines.append(f"- cohesive (a = 1e-3) over dry: {coh['ours_loop'] / one['ours_loop']:.2f} (target >= 0.9)")
    if len(scaling) > 1:
        lines.append(f"- cost per particle-step from N = {scaling[0]['N']} to {scaling[-1]['N']}: "
                     f"{scaling[0]['ns']:.0f} to {scaling[-1]['ns']:.0f} ns (target: flat)")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "performance.md"))
    ap.add_argument("--workdir")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    sim = os.path.join(build, "tools", "dem-sim")
    export = os.path.join(build, "tools", "dem-export")
    work = args.workdir or tempfile.mkdtemp(prefix="dem-perf-")
    os.makedirs(work, exist_ok=True)
    n = 2048 if args.quick else 8192
    steps = 300 if args.quick else args.steps
    reps = 1 if args.quick else args.reps

    data = {}
    for phi in (0.80, 0.75):
        h5 = os.path.join(work, f"relaxed-{phi}.h5")
        data[phi] = os.path.join(work, f"relaxed-{phi}-{n}.data")
        if not os.path.exists(data[phi]):
            if os.path.exists(h5):
                os.remove(h5)
            # KE/N < 1e-6: relaxed enough for timing (the cost does not depend on the last digits).
            run([sim, "--N", str(n), "--phi", str(phi), "--relax-ke", "1e-6", "--steps", "0", "--out", h5, "-q"])
            run([export, h5, "--format", "lammps-data", "--out", data[phi]])

    rows = []
    cases = [(phi, rate, a) for phi in (0.80, 0.75) for rate in (1e-4, 1e-3) for a in (0.0, 1e-3)]
    if args.quick:
        cases = cases[:2]
    for phi, rate, a in cases:
        for threads in (1, 2):
            lmp_loop, lmp_wall, ours_loop, ours_wall = [], [], [], []
            for _ in range(reps):  # interleaved: LAMMPS, dem-sim, LAMMPS, dem-sim, ...
                l, w = lammps(data[phi], rate, steps, threads)
                lmp_loop.append(l)
                lmp_wall.append(w)
                l, w = demsim(sim, data[phi], rate, steps, threads, a, work)
                ours_loop.append(l)
                ours_wall.append(w)
            ps = lambda t: n * steps / statistics.median(t)
            rows.append(dict(phi=phi, rate=rate, a=a, threads=threads, lmp_loop=ps(lmp_loop), ours_loop=ps(ours_loop),
                             lmp_wall=ps(lmp_wall), ours_wall=ps(ours_wall)))
            r = rows[-1]
            print(f"phi {phi} rate {rate:g} a {a:g} threads {threads}: LAMMPS {r['lmp_loop']:.3g} ps/s, "
                  f"dem-sim {r['ours_loop']:.3g} ps/s, ratio {r['ours_loop'] / r['lmp_loop']:.2f}", flush=True)

    scaling = []
    base_small = os.path.join(work, "relaxed-0.8-1024.data")
    if not os.path.exists(base_small):
        h5 = os.path.join(work, "relaxed-1024.h5")
        if os.path.exists(h5):
            os.remove(h5)
        run([sim, "--N", "1024", "--phi", "0.8", "--relax-ke", "1e-6", "--steps", "0", "--out", h5, "-q"])
        run([export, h5, "--format", "lammps-data", "--out", base_small])
    sizes = [(1024, base_small, 1), (8192, data[0.80], 1), (65536, base_small, 8), (524288, data[0.80], 8)]
    if args.quick:
        sizes = sizes[:2]
    for size, src, k in sizes:
        path = src if k == 1 else os.path.join(work, f"tiled-{size}.data")
        if k > 1 and not os.path.exists(path):
            tile(src, path, k)
        s = max(50, int(2e8 / size / 10)) if not args.quick else 100
        loop, wall = demsim(sim, path, 1e-4, s, 1, 0.0, work)
        out_file = os.path.join(work, "bench-run.h5")
        os.remove(out_file)
        rss = peak_rss_kib([sim, "--from-lammps", path, "--shear-rate", "1e-4", "--steps", "20", "--checkpoint-wall", "0",
                            "--out", out_file, "-q"])
        scaling.append(dict(N=size, steps=s, ns=1e9 * loop / (size * s), bytes=1024 * rss / size))
        print(f"N {size}: {scaling[-1]['ns']:.1f} ns per particle-step, {scaling[-1]['bytes']:.0f} bytes per particle", flush=True)

    machine = f"{os.cpu_count()} cores, " + next(
        (l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    lmp_version = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout.splitlines()
    lmp_version = next((l.strip() for l in lmp_version if l.startswith("Large-scale")), "lammps (Debian)")
    with open(args.out, "w") as f:
        f.write(f"""# Performance

Regenerate this page with `bench/performance/run.sh build` (about 5 minutes; `--quick` for a smoke
run). Machine: {machine}; LAMMPS: {lmp_version}, Debian package, MPI ranks for LAMMPS threads;
dem-sim: OpenMP threads, Release build, `-march=native`. N = {n}, {steps} steps per run, median of
{reps} interleaved repetitions, from one relaxed configuration per packing fraction (KE/N < 1e-6)
run from the same LAMMPS data file by both codes. Particle-steps per second (ps/s); "loop" excludes
start-up as LAMMPS's Loop time does, "process" is the whole command. These machines are noisy:
compare within a row.

| phi | rate | a | threads | LAMMPS loop ps/s | dem-sim loop ps/s | ratio (loop) | LAMMPS process ps/s | dem-sim process ps/s | ratio (process) |
|---|---|---|---|---|---|---|---|---|---|
""")
        for r in rows:
            f.write(f"| {r['phi']} | {r['rate']:g} | {r['a']:g} | {r['threads']} | {r['lmp_loop']:.3g} | {r['ours_loop']:.3g} | "
                    f"{r['ours_loop'] / r['lmp_loop']:.2f} | {r['lmp_wall']:.3g} | {r['ours_wall']:.3g} | "
                    f"{r['ours_wall'] / r['lmp_wall']:.2f} |\n")
        f.write("\nLAMMPS has no attraction: rows with a = 1e-3 compare cohesive dem-sim with dry LAMMPS on the same file.\n\n")
        f.write("## Scaling (dem-sim alone, one thread, dry, phi = 0.80, rate 1e-4)\n\n"
                "| N | steps | ns per particle-step | peak memory per particle [bytes] |\n|---|---|---|---|\n")
        for s in scaling:
            f.write(f"| {s['N']} | {s['steps']} | {s['ns']:.1f} | {s['bytes']:.0f} |\n")
        f.write("\n" + targets_section(rows, scaling))
        f.write(WHERE_THE_TIME_GOES)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
