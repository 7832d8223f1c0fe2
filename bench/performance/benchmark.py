#!/usr/bin/env python3
"""dem-sim against stock LAMMPS on the paper's system, side by side in one invocation.

One relaxed configuration per packing fraction is prepared by dem-sim and exported as a LAMMPS
data file; LAMMPS (bench/performance/lammps-fromdata.in: pair gran/hooke/history, fix nve/sphere
disc, fix deform remap v) and dem-sim --from-lammps then run the same file for the same steps,
in interleaved repetitions. Reported: particle-steps per second from the loop time (LAMMPS "Loop
time"; dem-sim's shear-loop time, both without start-up) and from the whole process, and their
ratio. LAMMPS has no cohesion, so cohesive dem-sim runs are compared with the dry LAMMPS run
of the same file. A scaling table (one thread, N from 1024 to 524288 by tiling relaxed
configurations) gives cost per particle-step of dem-sim and of LAMMPS on the same files, dem-sim's
peak memory per particle, and what the machine's memory gives one thread.

Usage: benchmark.py BUILD_DIR [--quick] [--reps R] [--steps S] [--out docs/performance.md]
       benchmark.py BUILD_DIR --data FILE [--rates 1e-4,1e-3] [--reps R] [--steps S] [--out PAGE]
(--data: only the side-by-side table, on a relaxed configuration of one's own.)
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PEER = os.path.join(HERE, "lammps-fromdata.in")
# One-thread runs are pinned, both codes' runs of a repetition to the same CPU, the CPUs in turn
# from one repetition to the next. On this VM one vCPU ran up to 27 % slower than the other for
# minutes at a time (the same dem-sim run, 0.49 s against 0.63 s), and an unpinned process lands
# on either: a ratio between two unpinned runs could compare two different CPUs.
CPUS = sorted(os.sched_getaffinity(0))


def one_thread_cpu(repetition):
    """The CPU for the one-thread runs of this repetition."""
    return CPUS[repetition % len(CPUS)]


def run(cmd, env=None, cpu=None):
    t0 = time.perf_counter()
    pin = None if cpu is None else (lambda: os.sched_setaffinity(0, {cpu}))
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, preexec_fn=pin)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}\n{r.stdout[-1500:]}\n{r.stderr[-1500:]}")
    return r.stdout + r.stderr, wall


def peak_rss_kib(cmd):
    r = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}\n{r.stderr[-1500:]}")
    return int(r.stderr.strip().splitlines()[-1])


def lammps(data, rate, steps, ranks, cpu=None):
    cmd = ["lmp", "-in", PEER, "-var", "data", data, "-var", "rate", str(rate), "-var", "steps", str(steps),
           "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    out, wall = run(cmd, env=dict(os.environ, OMP_NUM_THREADS="1"), cpu=cpu)
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", out).group(1))
    return loop, wall


def demsim(sim, data, rate, steps, threads, attraction, work, extra=(), cpu=None):
    return demsim_output(sim, data, rate, steps, threads, attraction, work, extra, cpu)[:2]


def demsim_output(sim, data, rate, steps, threads, attraction, work, extra=(), cpu=None):
    """demsim, and its output."""
    out_file = os.path.join(work, "bench-run.h5")
    if os.path.exists(out_file):
        os.remove(out_file)
    options = {"--sample-interval": str(steps), "--checkpoint-wall": "0"}
    extra = list(extra)
    for k in range(0, len(extra), 2):
        options[extra[k]] = extra[k + 1]
    cmd = [sim, "--from-lammps", data, "--shear-rate", str(rate), "--steps", str(steps), "--threads", str(threads),
           "--attraction", str(attraction), "--out", out_file] + [x for kv in options.items() for x in kv]
    out, wall = run(cmd, cpu=cpu)
    loop = float(re.search(r"shear: .*?, ([0-9.]+) s \(", out).group(1))
    return loop, wall, out


def list_builds(demsim_out):
    return int(re.search(r"shear: [0-9]+ steps, .*?, ([0-9]+) list builds", demsim_out).group(1))


def marginal_costs(jobs, reps, work):
    """Marginal seconds of each job's `steps` steps, one thread, dry: (t(2 steps) - t(steps)), the best
    of `reps` repetitions of each, which leaves out what a run pays once whatever its length (the last
    frame and checkpoint, first touch of memory); and the list builds of the longer run. A job is
    (sim, data, rate, steps, peer_steps): with `peer_steps` > 0, LAMMPS on one rank runs the same file
    alike and its marginal seconds of `peer_steps` steps come third (else None). The repetitions go
    round all the jobs in turn, so that a slow phase of a shared machine (a minute or two at a time)
    costs every job one repetition rather than one job all of them."""
    times = [{1: [], 2: []} for _ in jobs]
    peer = [{1: [], 2: []} for _ in jobs]
    builds = [0 for _ in jobs]
    for repetition in range(reps):
        cpu = one_thread_cpu(repetition)
        for k, (sim, data, rate, steps, peer_steps) in enumerate(jobs):
            for f in (1, 2):
                t, _, text = demsim_output(sim, data, rate, f * steps, 1, 0.0, work, cpu=cpu)
                times[k][f].append(t)
                if f == 2:
                    builds[k] = list_builds(text)
                if peer_steps:
                    peer[k][f].append(lammps(data, rate, f * peer_steps, 1, cpu)[0])
    results = []
    for k, (_, _, _, _, peer_steps) in enumerate(jobs):
        peer_cost = max(min(peer[k][2]) - min(peer[k][1]), 1e-9) if peer_steps else None
        results.append((max(min(times[k][2]) - min(times[k][1]), 1e-9), builds[k], peer_cost))
    return results


def kernel_and_loads(build, data_file, n, quick):
    """dem-bench-kernel on a fixed state: ns per particle of the force evaluation, of its loads and
    stores alone (the same traversal without the arithmetic), and of the evaluation tile by tile with
    each tile evaluated 4 times in a row (the best case of temporal blocking)."""
    reps = 10 if quick else max(10, int(2e7 / n))
    out, _ = run([os.path.join(build, "bench", "dem-bench-kernel"), data_file, "100", str(reps)],
                 env=dict(os.environ, OMP_NUM_THREADS="1"))
    force = float(re.search(r"force evaluation: ([0-9.]+) ns", out).group(1))
    loads = float(re.search(r"loads and stores alone: ([0-9.]+) ns", out).group(1))
    reuse = float(re.search(r"evaluated 4 times in a row: ([0-9.]+) ns", out).group(1))
    return force, loads, reuse


def machine_probe(build, options=()):
    """What the machine gives two threads now (bench/machine): vector and scalar speed-ups, line round trip;
    with ["--memory"], one thread's dependent-load times by working set and its streaming bandwidth."""
    out, _ = run([os.path.join(build, "bench", "dem-bench-machine")] + list(options))
    return {key: float(value) for key, value in (line.split() for line in out.split("\n") if line.strip())}


def tile(src, dst, k, rate=0.0):
    """A k x k tiling of a periodic configuration as a new data file. A sheared one (tilt xy, shear
    rate `rate`) is tiled as its Lees-Edwards images lie: the copy in row ty shifted by ty xy and
    moving faster by ty rate Ly, the big box's tilt k xy (its mean flow kept centred)."""
    with open(src) as f:
        lines = f.read().splitlines()
    a, v = lines.index("Atoms # sphere"), lines.index("Velocities")
    atoms = [l.split() for l in lines[a + 1:v] if l.strip()]
    vels = {l.split()[0]: l.split() for l in lines[v + 1:] if l.strip()}
    bound = lambda key: [float(x) for x in next(l for l in lines if l.endswith(key)).split()[:2]]
    (x0, x1), (y0, y1) = bound("xlo xhi"), bound("ylo yhi")
    tilt = next((float(l.split()[0]) for l in lines if l.endswith("xy xz yz")), 0.0)
    lx, ly, n = x1 - x0, y1 - y0, len(atoms)
    big_lx, big_tilt = k * lx, k * tilt
    big_tilt -= big_lx * round(big_tilt / big_lx)  # into [-Lx/2, Lx/2], as LAMMPS wants it
    out = [f"tiled {k}x{k} from {os.path.basename(src)}", "", f"{n * k * k} atoms", "2 atom types", "",
           f"{x0!r} {x0 + big_lx!r} xlo xhi", f"{y0!r} {y0 + k * ly!r} ylo yhi", "-0.5 0.5 zlo zhi",
           f"{big_tilt!r} 0 0 xy xz yz", "", "Atoms # sphere", ""]
    vel_out = []
    for ty in range(k):
        for tx in range(k):
            base = (ty * k + tx) * n
            for r in atoms:
                x = float(r[4]) + tx * lx + ty * tilt
                if not x0 <= x < x0 + big_lx:
                    x = x0 + (x - x0) % big_lx
                out.append(f"{int(r[0]) + base} {r[1]} {r[2]} {r[3]} {x!r} {float(r[5]) + ty * ly!r} 0 0 0 0")
                w = vels[r[0]]
                vx = w[1] if rate == 0.0 else repr(float(w[1]) + rate * ly * (ty - (k - 1) / 2))
                vel_out.append(f"{int(r[0]) + base} {vx} " + " ".join(w[2:]))
    with open(dst, "w") as f:
        f.write("\n".join(out + ["", "Velocities", ""] + vel_out) + "\n")


WHERE_THE_TIME_GOES = """
Where the time goes: the pair kernel is about 80 % of a step, the one pass over the particles about
10 %, list builds the rest. Particles are stored in the neighbour list's cell order (cells along a
Hilbert curve, renumbered at every build) and visited in blocks of 16, held as two AVX-512 registers
so that two independent halves of the long pair-law chain run side by side; the blocks walk their
neighbour rows together. Rows are stored slot-major and sorted by separation beyond the interaction
range, blocks are balanced by their number of contacts, a slot where no lane touches is skipped and
slots that cannot have closed in since the build (or since their gaps were last measured again, once
that bound had grown by 0.01 d0) are not read; every particle sums its own forces (no scatter,
bitwise the same for any thread count, split or storage order). Neighbour records are transposed in
registers; the Lees-Edwards image needs one fold (offset centred into [-Lx/2, Lx/2)). The Coulomb
cap is first tested on squares, so the square root and division run only for a register with a lane
near the cap; the attraction is one branch-free expression, kn max(d - r, r - l_c). The kernel is
bound by the throughput of the vector pipes (about 140 operations per register of 8 pairs, LAMMPS's
arithmetic without FMA; the square root and two divisions per pair take about a quarter of it). The
rest of a step is one pass: the previous step's second half-kick (left pending when no sample is
due), the first half-kick, drift, displacement check, wrap and the kernel's records. Between samples
and list builds the steps run inside one parallel region (Simulation::advance) with one one-line
barrier per step; each thread keeps its own particles, the records along the seams that another
thread's blocks read cross through a halo (packed by their owner after its drift, copied by the
reader beyond the kernel positions), and the split follows the threads' measured speeds. In systems
beyond the caches (from 49152 particles) each block asks the memory for the list entries and springs
of the block 4 ahead and for the neighbours' records of the block 2 ahead; what remains at large N
is the step's memory traffic, about 600 bytes per particle-step, and more in a sheared steady state,
whose list reads more slots as a list ages (docs/architecture.md). The list lives as long as the
non-affine motion allows (its skin criterion works in the frame that shears with the box), so a tall
box rebuilds no more often than a small one. From 32768 particles each list's skin follows how long
the last one lived (0.1 first, lists of about 400 steps, within [0.05, 0.3]): beyond the caches an
old list costs more per step than a build (docs/architecture.md, "A skin that follows the list's
lifetime"). The LAMMPS runs keep the peer input's fixed skin 0.3 (`neighbor 0.3 bin`).

Two threads: the kernel needs whole cores. When the VM's two vCPUs are not two whole cores (the
"machine" column falls towards 1, or the cores are loaded by a neighbour), dem-sim's second
thread gains least, LAMMPS's latency-bound scalar code gains more; the thread counts are
interleaved in every repetition so that both codes see the same machine.
"""


def two_over_one(rows, key):
    """Two threads' rate over one thread's, per case of the table (rows come in pairs)."""
    return [b[key] / a[key] for a, b in zip(rows[0::2], rows[1::2]) if a["threads"] == 1 and b["threads"] == 2]


def median(values):
    v = sorted(values)
    return 0.5 * (v[(len(v) - 1) // 2] + v[len(v) // 2])


def targets_section(rows, scaling, effect_rows):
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
        ours, theirs = two_over_one(rows, "ours_loop"), two_over_one(rows, "lmp_loop")
        lines.append(f"- two threads over one, dry, phi 0.80, rate 1e-4: {two['ours_loop'] / one['ours_loop']:.2f} "
                     f"(target 1.7, aim 1.9); LAMMPS's two ranks: {two['lmp_loop'] / one['lmp_loop']:.2f}; over all "
                     f"{len(ours)} cases: median {median(ours):.2f}, {min(ours):.2f} to {max(ours):.2f} (LAMMPS: median "
                     f"{median(theirs):.2f}, {min(theirs):.2f} to {max(theirs):.2f})")
        if note := shared_core_note(rows):
            lines.append(note)
    if note := cpu_note(rows):
        lines.append(note)
    cohesive = next((over_dry for name, _, over_dry in effect_rows if name.startswith("cohesive")), None)
    if cohesive:
        line = (f"- cohesive (a = 1e-3) over dry, each run beside a dry one, median of the pairs: {cohesive:.2f} "
                "(target >= 0.9)")
        if one and coh:
            line += f"; in the table above (also interleaved): {coh['ours_loop'] / one['ours_loop']:.2f}"
        lines.append(line)
    if len(scaling) > 1:
        lines.append(f"- cost per particle-step from N = {scaling[0]['N']} to {scaling[-1]['N']}: "
                     f"{scaling[0]['ns']:.0f} to {scaling[-1]['ns']:.0f} ns relaxed, {scaling[0]['sheared_ns']:.0f} to "
                     f"{scaling[-1]['sheared_ns']:.0f} ns sheared with list builds (target: flat); LAMMPS on the "
                     f"same relaxed files from {scaling[0]['peer_ns']:.0f} to {scaling[-1]['peer_ns']:.0f} ns; the force "
                     f"evaluation's loads and stores alone grow from {scaling[0]['loads_ns']:.1f} to "
                     f"{scaling[-1]['loads_ns']:.1f} ns while the whole evaluation grows from "
                     f"{scaling[0]['kernel_ns']:.1f} to {scaling[-1]['kernel_ns']:.1f} ns, and with each tile "
                     f"evaluated 4 times in a row (the best case of temporal blocking) from "
                     f"{scaling[0]['reuse_ns']:.1f} to {scaling[-1]['reuse_ns']:.1f} ns")
    return "\n".join(lines) + "\n"


def side_by_side(build, data_file, n, rate, steps, reps, work, label):
    """LAMMPS and dem-sim on one data file at one shear rate: dry and cohesive (a = 1e-3), one thread
    and two, interleaved in every repetition. Rows of particle-steps per second (best repetition),
    and what the machine gave two threads just before (machine_probe)."""
    sim = os.path.join(build, "tools", "dem-sim")
    machine = machine_probe(build)
    keys = [(a, threads) for a in (0.0, 1e-3) for threads in (1, 2)]
    times = {key: dict(lmp_loop=[], lmp_wall=[], ours_loop=[], ours_wall=[]) for key in keys}
    cpus = []  # the CPU of each repetition's one-thread runs
    # Interleaved: in every repetition LAMMPS and dem-sim, one thread and two, dry and cohesive, so
    # that every row of a case saw the machine in the same states. LAMMPS has no attraction: its dry
    # run stands beside both dem-sim runs.
    for repetition in range(reps):
        cpus.append(one_thread_cpu(repetition))
        for threads in (1, 2):
            cpu = cpus[-1] if threads == 1 else None
            l, w = lammps(data_file, rate, steps, threads, cpu)
            for a in (0.0, 1e-3):
                times[(a, threads)]["lmp_loop"].append(l)
                times[(a, threads)]["lmp_wall"].append(w)
            for a in (0.0, 1e-3):
                l, w = demsim(sim, data_file, rate, steps, threads, a, work, cpu=cpu)
                times[(a, threads)]["ours_loop"].append(l)
                times[(a, threads)]["ours_wall"].append(w)
    ps = lambda t: n * steps / min(t)
    spread = lambda t: max(t) / min(t) - 1.0  # slowest repetition over the fastest
    rows = []
    for a, threads in keys:
        # One thread's best on each CPU: how far apart the VM's CPUs were (a ratio is within one).
        by_cpu = {c: (n * steps / min(t for t, u in zip(times[(a, threads)]["lmp_loop"], cpus) if u == c),
                      n * steps / min(t for t, u in zip(times[(a, threads)]["ours_loop"], cpus) if u == c))
                  for c in sorted(set(cpus))} if threads == 1 else {}
        rows.append(dict(label, rate=rate, a=a, threads=threads, machine=machine["vector_speedup"], by_cpu=by_cpu,
                         ours_spread=spread(times[(a, threads)]["ours_loop"]),
                         lmp_spread=spread(times[(a, threads)]["lmp_loop"]),
                         **{key: ps(value) for key, value in times[(a, threads)].items()}))
        r = rows[-1]
        print(f"{''.join(f'{k} {v} ' for k, v in label.items())}rate {rate:g} a {a:g} threads {threads}: "
              f"LAMMPS {r['lmp_loop']:.3g} ps/s, dem-sim {r['ours_loop']:.3g} ps/s, "
              f"ratio {r['ours_loop'] / r['lmp_loop']:.2f}", flush=True)
    return rows, machine


def atom_count(data_file):
    """The "N atoms" line of a LAMMPS data file's header."""
    try:
        with open(data_file, errors="replace") as f:
            for line in f:
                m = re.match(r"\s*(\d+)\s+atoms\b", line)
                if m:
                    return int(m.group(1))
    except OSError as e:
        sys.exit(f"benchmark: cannot read data file {data_file}: {e.strerror}")
    sys.exit(f"benchmark: {data_file} is not a LAMMPS data file (no 'N atoms' line)")


def cpu_note(rows):
    """A line on how far apart the CPUs were for one thread (dry rows), or None on one CPU."""
    dry = [r for r in rows if r["threads"] == 1 and r["a"] == 0.0 and len(r["by_cpu"]) > 1]
    if not dry:
        return None
    parts = []
    for r in dry:
        where = f"phi {r['phi']} " if "phi" in r else ""
        cpus = sorted(r["by_cpu"])
        part = (f"{where}rate {r['rate']:g}: dem-sim " +
                " / ".join(f"{r['by_cpu'][c][1]:.3g}" for c in cpus) + ", LAMMPS " +
                " / ".join(f"{r['by_cpu'][c][0]:.3g}" for c in cpus) + " ps/s, ratio " +
                " / ".join(f"{r['by_cpu'][c][1] / r['by_cpu'][c][0]:.2f}" for c in cpus))
        # Two threads against what the CPUs give one thread each, summed: where the CPUs differ in
        # speed, this is the fair measure of what the second thread adds.
        two = next((t for t in rows if t["threads"] == 2 and t["a"] == 0.0 and t["rate"] == r["rate"]
                    and t.get("phi") == r.get("phi")), None)
        if two and len(cpus) == 2:
            ours = two["ours_loop"] / sum(r["by_cpu"][c][1] for c in cpus)
            theirs = two["lmp_loop"] / sum(r["by_cpu"][c][0] for c in cpus)
            part += f"; two threads {ours:.2f} of the two CPUs' one-thread rates summed (LAMMPS {theirs:.2f})"
        parts.append(part)
    return (f"- one thread, dry, best on CPU {' / '.join(str(c) for c in sorted(dry[0]['by_cpu']))} (each "
            "repetition's one-thread runs, both codes', pinned to one CPU, the CPUs in turn): " + "; ".join(parts))


def shared_core_note(rows):
    """A line for the summary when the VM's probe found the two vCPUs sharing one core's vector
    units before some case (the machine column well below 2), else None."""
    lowest = min(r["machine"] for r in rows)
    if lowest >= 1.5:
        return None
    return (f"- the VM gave two threads only {lowest:.2f} times one thread's throughput on its vector probe "
            "before some cases (\"machine\" column): there its two vCPUs shared one core's vector units (SMT "
            "siblings, or one core's time split), and no vectorised code gains from a second thread; compare "
            "the two-thread rows only where the column is near 2")


def given_file_page(data_file, n, rows, steps, reps):
    """The side-by-side table for a data file the user gave (--data)."""
    lines = [f"# dem-sim against stock LAMMPS on {os.path.basename(data_file)}", "",
             f"N = {n}, {steps} steps per run, best of {reps} interleaved repetitions (a repetition's one-thread "
             "runs of both codes pinned to one CPU, the CPUs in turn), run from the file by both "
             "codes (`bench/performance/run.sh BUILD --data FILE`). LAMMPS has no attraction: rows with a = 1e-3 "
             "compare cohesive dem-sim with the dry LAMMPS run of the same repetitions. \"machine\": what the VM "
             "gave two threads just before the case (docs/performance.md).", "",
             "| rate | a | threads | LAMMPS loop ps/s | dem-sim loop ps/s | ratio (loop) | ratio (process) | machine |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['rate']:g} | {r['a']:g} | {r['threads']} | {r['lmp_loop']:.3g} | {r['ours_loop']:.3g} | "
                     f"{r['ours_loop'] / r['lmp_loop']:.2f} | {r['ours_wall'] / r['lmp_wall']:.2f} | {r['machine']:.2f} |")
    lines.append("")
    for rate in sorted({r["rate"] for r in rows}):
        by = {(r["a"], r["threads"]): r for r in rows if r["rate"] == rate}
        lines.append(f"- rate {rate:g}: two threads over one {by[(0.0, 2)]['ours_loop'] / by[(0.0, 1)]['ours_loop']:.2f} "
                     f"(LAMMPS's two ranks {by[(0.0, 2)]['lmp_loop'] / by[(0.0, 1)]['lmp_loop']:.2f}); cohesive over dry "
                     f"{by[(1e-3, 1)]['ours_loop'] / by[(0.0, 1)]['ours_loop']:.2f}")
    if note := shared_core_note(rows):
        lines.append(note)
    if note := cpu_note(rows):
        lines.append(note)
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reps", type=int, help="interleaved repetitions (default 3, with --data 5; 1 "
                                             "with --quick)")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--out", help="the page (default docs/performance.md; with --data, printed)")
    ap.add_argument("--workdir")
    ap.add_argument("--data", help="only the side-by-side table, on this LAMMPS data file (a relaxed "
                                   "configuration of one's own); written to --out, else printed")
    ap.add_argument("--rates", default="1e-4,1e-3", help="with --data: shear rates, comma-separated")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    sim = os.path.join(build, "tools", "dem-sim")
    export = os.path.join(build, "tools", "dem-export")
    for tool in (sim, export):
        if not os.access(tool, os.X_OK):
            sys.exit(f"benchmark: {tool} not found: build first (cmake --build {args.build})")
    work = args.workdir or tempfile.mkdtemp(prefix="dem-perf-")
    os.makedirs(work, exist_ok=True)
    steps = 300 if args.quick else args.steps
    if args.reps is not None and args.reps < 1:
        sys.exit(f"benchmark: --reps {args.reps}: need at least one repetition")
    # A file of one's own is one short table: five repetitions cost about a minute at N = 8192, and
    # the best of five rides out more of this VM's slow phases (the two-thread rows of three
    # repetitions scattered from 1.57 to 2.08 times one thread between cases of one run).
    reps = args.reps or (1 if args.quick else 5 if args.data else 3)
    if args.data:
        try:
            rates = [float(r) for r in args.rates.split(",")]
        except ValueError:
            sys.exit(f"benchmark: --rates {args.rates}: expected numbers separated by commas")
        n = atom_count(args.data)
        if args.out and os.path.exists(args.out):
            sys.exit(f"benchmark: {args.out} exists: not overwritten (choose another --out)")
        rows = []
        for rate in rates:
            rows += side_by_side(build, os.path.abspath(args.data), n, rate, steps, reps, work, {})[0]
        page = given_file_page(args.data, n, rows, steps, reps)
        if args.out:
            with open(args.out, "w") as f:
                f.write(page)
            print(f"wrote {args.out}")
        else:
            print(page)
        return
    out = args.out or os.path.join(ROOT, "docs", "performance.md")
    n = 2048 if args.quick else 8192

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
    cases = [(phi, rate) for phi in (0.80, 0.75) for rate in (1e-4, 1e-3)]
    if args.quick:
        cases = cases[:1]
    probes = []
    for phi, rate in cases:
        case_rows, machine = side_by_side(build, data[phi], n, rate, steps, reps, work, dict(phi=phi))
        rows += case_rows
        probes.append(machine)

    # A configuration LAMMPS prepared itself (bench/performance/lammps-shear2d.in, 20000 relaxation
    # steps): particles in LAMMPS's random creation order, as a user's data file may be.
    peer_prep = os.path.join(os.path.dirname(PEER), "lammps-shear2d.in")
    lammps_data = os.path.join(work, f"lammps-prepared-{n}.data")
    if not os.path.exists(lammps_data):
        with open(peer_prep) as f:
            text = f.read().replace("run ${steps}", "run ${steps}\nwrite_data " + lammps_data)
        prep_in = os.path.join(work, "in.lammps-prepare")
        with open(prep_in, "w") as f:
            f.write(text)
        run(["lmp", "-in", prep_in, "-var", "N", str(n), "-var", "phi", "0.80", "-var", "rate", "1e-4", "-var",
             "relax", "20000", "-var", "steps", "0", "-var", "seed", "7", "-log", "none"])
    lammps_rows = []
    times = {threads: dict(lmp_loop=[], ours_loop=[]) for threads in (1, 2)}
    for repetition in range(reps):
        for threads in (1, 2):
            cpu = one_thread_cpu(repetition) if threads == 1 else None
            times[threads]["lmp_loop"].append(lammps(lammps_data, 1e-4, steps, threads, cpu)[0])
            times[threads]["ours_loop"].append(demsim(sim, lammps_data, 1e-4, steps, threads, 0.0, work, cpu=cpu)[0])
    for threads in (1, 2):
        ps = lambda t: n * steps / min(t)
        lammps_rows.append(dict(threads=threads, lmp_loop=ps(times[threads]["lmp_loop"]),
                                ours_loop=ps(times[threads]["ours_loop"])))
        r = lammps_rows[-1]
        print(f"LAMMPS-prepared, threads {threads}: LAMMPS {r['lmp_loop']:.3g} ps/s, dem-sim {r['ours_loop']:.3g} ps/s, "
              f"ratio {r['ours_loop'] / r['lmp_loop']:.2f}", flush=True)

    # Only the effects a scene calls for: each variant against the full dry kernel, interleaved.
    # The reference for "dry pays nothing for attraction" is a build with no attraction code.
    no_attraction = os.path.join(work, "build-no-attraction")
    for cmd in (["cmake", "-S", ROOT, "-B", no_attraction, "-DCMAKE_BUILD_TYPE=Release", "-DDEM_BUILD_TESTS=OFF",
                 "-DDEM_ATTRACTION_KERNELS=OFF"], ["cmake", "--build", no_attraction, "-j2", "--target", "dem-sim"]):
        run(cmd)
    sim_no_attraction = os.path.join(no_attraction, "tools", "dem-sim")
    variants = [
        ("dry: repulsion+damping+friction (reference)", 1e-4, 0.0, []),
        ("dry, built without any attraction code (DEM_ATTRACTION_KERNELS=OFF)", 1e-4, 0.0, ["binary", sim_no_attraction]),
        ("cohesive: + attraction (a = 1e-3)", 1e-4, 1e-3, []),
        ("frictionless: mu = 0, kt = 0", 1e-4, 0.0, ["--mu", "0", "--kt", "0"]),
        ("undamped: gamma-n = 0", 1e-4, 0.0, ["--gamma-n", "0"]),
        ("unsheared box: rate 0 (no image terms)", 0.0, 0.0, []),
        ("stress sampled every step", 1e-4, 0.0, ["--sample-interval", "1"]),
        ("stress sampled every 10 steps", 1e-4, 0.0, ["--sample-interval", "10"]),
    ]
    # Each variant runs right after a dry reference run, on the same CPU: the pair saw the machine
    # in nearly the same state, and its ratio is taken per pair, the median over the repetitions
    # (a slow phase of this VM lasts tens of seconds and can take every reference run of a CPU).
    effects = {v[0]: [] for v in variants}
    pair_ratios = {v[0]: [] for v in variants[1:]}
    reference = variants[0]
    for repetition in range(reps):
        cpu = one_thread_cpu(repetition)
        for name, rate, a, extra in variants[1:]:
            dry = demsim(sim, data[0.80], reference[1], steps, 1, reference[2], work, reference[3], cpu)[0]
            binary = extra[1] if extra[:1] == ["binary"] else sim
            options = [] if extra[:1] == ["binary"] else extra
            t = demsim(binary, data[0.80], rate, steps, 1, a, work, options, cpu)[0]
            effects[reference[0]].append(dry)
            effects[name].append(t)
            pair_ratios[name].append(dry / t)
    effect_rows = [(name, n * steps / min(t), median(pair_ratios[name]) if name in pair_ratios else 1.0)
                   for name, t in effects.items()]
    for name, ps, over_dry in effect_rows:
        print(f"{name}: {ps:.3g} ps/s ({over_dry:.2f} x dry)", flush=True)

    # Output cost: checkpoints and snapshot frames, per write and at the default cadences.
    out_steps = 4 * steps
    # A run without output, then one with 8 checkpoints and one with 8 frames, on one CPU in each
    # repetition: the extra time over the run beside it, the median over the repetitions.
    every = out_steps // 8
    plains, ckpt_extra, frame_extra = [], [], []
    for k in range(reps):
        cpu = one_thread_cpu(k)
        plain_k = demsim(sim, data[0.80], 1e-4, out_steps, 1, 0.0, work, cpu=cpu)[0]
        ckpt_k = demsim(sim, data[0.80], 1e-4, out_steps, 1, 0.0, work, ["--checkpoint-interval", str(every)], cpu)[0]
        frames_k = demsim(sim, data[0.80], 1e-4, out_steps, 1, 0.0, work, ["--frame-interval", str(every)], cpu)[0]
        plains.append(plain_k)
        ckpt_extra.append(ckpt_k - plain_k)
        frame_extra.append(frames_k - plain_k)
    plain = min(plains)
    per_ckpt = max(0.0, median(ckpt_extra)) / 8
    per_frame = max(0.0, median(frame_extra)) / 8
    output = dict(plain=plain, steps=out_steps, per_ckpt=per_ckpt, per_frame=per_frame)
    print(f"checkpoint {1e3 * per_ckpt:.2f} ms each, frame {1e3 * per_frame:.2f} ms each", flush=True)

    scaling = []
    base_small = os.path.join(work, "relaxed-0.8-1024.data")
    if not os.path.exists(base_small):
        h5 = os.path.join(work, "relaxed-1024.h5")
        if os.path.exists(h5):
            os.remove(h5)
        run([sim, "--N", "1024", "--phi", "0.8", "--relax-ke", "1e-6", "--steps", "0", "--out", h5, "-q"])
        run([export, h5, "--format", "lammps-data", "--out", base_small])
    # Sheared steady states, as the paper's runs spend their time: each base configuration sheared to
    # strain 0.3 at rate 1e-3 (the flow profile developed), then tiled as its Lees-Edwards images.
    sheared_rate = 1e-3
    sheared_base = {}
    for base in (base_small, data[0.80]):
        sheared_base[base] = base.replace(".data", "-sheared.data")
        if not os.path.exists(sheared_base[base]):
            h5 = os.path.join(work, "shearing.h5")
            if os.path.exists(h5):
                os.remove(h5)
            shear_steps = 600 if args.quick else int(0.3 / (sheared_rate * 2.5e-3))
            run([sim, "--from-lammps", base, "--shear-rate", str(sheared_rate), "--steps", str(shear_steps),
                 "--checkpoint-wall", "0", "--sample-interval", str(shear_steps), "--out", h5, "-q"])
            run([export, h5, "--format", "lammps-data", "--out", sheared_base[base]])
    sizes = [(1024, base_small, 1), (n, data[0.80], 1), (65536, base_small, 8), (64 * n, data[0.80], 8)]
    if args.quick:
        sizes = sizes[:2]
    # Every file first, then the timed runs, all sizes in turn in each repetition.
    files = []
    for size, src, k in sizes:
        path = src if k == 1 else os.path.join(work, f"tiled-{size}.data")
        if k > 1 and not os.path.exists(path):
            tile(src, path, k)
        # The sheared state, long enough for list builds: the cost a long run pays per step.
        sheared = sheared_base[src] if k == 1 else os.path.join(work, f"tiled-{size}-sheared.data")
        if k > 1 and not os.path.exists(sheared):
            tile(sheared_base[src], sheared, k, sheared_rate)
        s = max(50, int(2e8 / size / 10)) if not args.quick else 100
        # LAMMPS alike on the same file, a few seconds a run (it takes about 5 times longer a step).
        s_peer = 40 if args.quick else max(40, int(4e7 / size))
        s_sheared = 100 if args.quick else max(1000, int(2e8 / size / 10))
        files.append((size, path, sheared, s, s_peer, s_sheared))
    jobs = [(sim, path, 1e-4, s, s_peer) for _, path, _, s, s_peer, _ in files]
    jobs += [(sim, sheared, sheared_rate, s_sheared, 0) for _, _, sheared, _, _, s_sheared in files]
    costs = marginal_costs(jobs, reps, work)
    for i, (size, path, sheared, s, s_peer, s_sheared) in enumerate(files):
        loop, _, peer_loop = costs[i]
        sheared_loop, sheared_builds, _ = costs[len(files) + i]
        out_file = os.path.join(work, "bench-run.h5")
        if os.path.exists(out_file):
            os.remove(out_file)
        rss = peak_rss_kib([sim, "--from-lammps", path, "--shear-rate", "1e-4", "--steps", "20", "--checkpoint-wall", "0",
                            "--out", out_file, "-q"])
        kernel_ns, loads_ns, reuse_ns = kernel_and_loads(build, path, size, args.quick)
        scaling.append(dict(N=size, steps=s, ns=1e9 * loop / (size * s), bytes=1024 * rss / size,
                            sheared_steps=s_sheared, sheared_ns=1e9 * sheared_loop / (size * s_sheared),
                            builds_per_1000=1000.0 * sheared_builds / (2 * s_sheared),
                            kernel_ns=kernel_ns, loads_ns=loads_ns, reuse_ns=reuse_ns, peer_steps=s_peer,
                            peer_ns=1e9 * peer_loop / (size * s_peer)))
        r = scaling[-1]
        print(f"N {size}: {r['ns']:.1f} ns per particle-step (LAMMPS {r['peer_ns']:.1f}), sheared {r['sheared_ns']:.1f} ns "
              f"({r['builds_per_1000']:.2f} list builds per 1000 steps), {r['bytes']:.0f} bytes per particle; "
              f"force evaluation {kernel_ns:.1f} ns, its loads and stores alone {loads_ns:.1f} ns, "
              f"each tile 4 times in a row {reuse_ns:.1f} ns", flush=True)

    memory = machine_probe(build, ["--memory"])
    machine = f"{os.cpu_count()} cores, " + next(
        (l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    lmp_version = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout.splitlines()
    lmp_version = next((l.strip() for l in lmp_version if l.startswith("Large-scale")), "lammps (Debian)")
    with open(out, "w") as f:
        f.write(f"""# Performance

Regenerate this page with `bench/performance/run.sh build` (about 15 minutes; `--quick` for a smoke
run). Machine: {machine}; LAMMPS: {lmp_version}, Debian package, MPI ranks for LAMMPS threads;
dem-sim: OpenMP threads, Release build, `-march=native`. N = {n}, {steps} steps per run, the best of
{reps} interleaved repetitions (on a shared machine noise only ever adds time; both codes alike; a
repetition's one-thread runs of both codes pinned to one CPU, the CPUs in turn, as this VM's CPUs
need not run at the same speed), from one relaxed configuration per packing fraction (KE/N < 1e-6)
run from the same LAMMPS data file by both codes. Particle-steps per second (ps/s); "loop" excludes
start-up as LAMMPS's Loop time does (dem-sim's includes the samples and the frame of the last step,
not the final checkpoint written after the run, as LAMMPS's leaves out a write_restart), "process"
is the whole command. These machines are noisy: compare within a row.

| phi | rate | a | threads | LAMMPS loop ps/s | dem-sim loop ps/s | ratio (loop) | LAMMPS process ps/s | dem-sim process ps/s | ratio (process) | machine |
|---|---|---|---|---|---|---|---|---|---|---|
""")
        for r in rows:
            f.write(f"| {r['phi']} | {r['rate']:g} | {r['a']:g} | {r['threads']} | {r['lmp_loop']:.3g} | {r['ours_loop']:.3g} | "
                    f"{r['ours_loop'] / r['lmp_loop']:.2f} | {r['lmp_wall']:.3g} | {r['ours_wall']:.3g} | "
                    f"{r['ours_wall'] / r['lmp_wall']:.2f} | {r['machine']:.2f} |\n")
        if reps > 1:
            ours = sorted(r["ours_spread"] for r in rows)
            lmp = sorted(r["lmp_spread"] for r in rows)
            f.write(f"\nHow noisy the machine was: the slowest of a row's {reps} repetitions took "
                    f"{100 * median(ours):.0f} % longer than the fastest at the median over the rows "
                    f"for dem-sim (at most {100 * ours[-1]:.0f} %), {100 * median(lmp):.0f} % for LAMMPS "
                    f"(at most {100 * lmp[-1]:.0f} %). A quiet machine gives a few per cent; tens of per cent "
                    "mean a neighbour on the host took the cores for a while, and then even the best "
                    "repetitions may be slow.\n")
        f.write("\nLAMMPS has no attraction: rows with a = 1e-3 compare cohesive dem-sim with the dry LAMMPS run of the same\n"
                "repetitions (the same file). All four rows of a case (dry and cohesive, one thread and two) are\n"
                "interleaved in every repetition.\n\n")
        f.write("\"machine\": what the VM gave two threads just before the case (`dem-bench-machine`): how much faster\n"
                "two threads ran a throughput-bound AVX-512 loop than one (2 = two whole cores; about 1 = two SMT\n"
                "siblings of one core, or one core's time shared). A latency-bound scalar loop, LAMMPS's kind of\n"
                "work, gained " + ", ".join(f"{p['scalar_speedup']:.2f}" for p in probes) + " over the same cases, and a\n"
                "cache line took " + ", ".join(f"{p['line_round_trip_ns']:.0f}" for p in probes) + " ns to go to the other\n"
                "thread and back. On this shared VM the state changes within seconds; both thread counts are\n"
                "interleaved in every repetition, so the two rows of a case saw the same machine.\n\n")
        f.write("## From a configuration LAMMPS prepared (dry, phi = 0.80, rate 1e-4)\n\n"
                "`bench/performance/lammps-shear2d.in` with 20000 relaxation steps, then `write_data`: the particles are\n"
                "in LAMMPS's random creation order (the configurations above are numbered in spatial order by\n"
                "dem-sim's preparation).\n\n"
                "| threads | LAMMPS loop ps/s | dem-sim loop ps/s | ratio |\n|---|---|---|---|\n")
        for r in lammps_rows:
            f.write(f"| {r['threads']} | {r['lmp_loop']:.3g} | {r['ours_loop']:.3g} | {r['ours_loop'] / r['lmp_loop']:.2f} |\n")
        if len(lammps_rows) == 2:
            f.write(f"\nTwo threads over one on this file: {lammps_rows[1]['ours_loop'] / lammps_rows[0]['ours_loop']:.2f} "
                    f"(LAMMPS's two ranks: {lammps_rows[1]['lmp_loop'] / lammps_rows[0]['lmp_loop']:.2f}).\n\n")
        f.write("## Scaling (one thread, dry, phi = 0.80, LAMMPS beside dem-sim)\n\n"
                "Marginal cost per particle-step: runs of s and 2s steps, (t(2s) - t(s)) / (N s), so that what a run\n"
                "pays once (its last frame and checkpoint, first touch of memory) is left out. *Relaxed*: the\n"
                "relaxed configurations at rate 1e-4 (too few steps for a list build); systems above 8192 tile\n"
                "them. *Sheared*: the same configurations sheared to strain 0.3 at rate 1e-3 (N = 1024 and 8192),\n"
                "tiled as their Lees-Edwards images for the larger systems, run on at rate 1e-3 for long enough\n"
                "that list builds (counted over the 2s-step run) are part of the cost, as in a production run.\n"
                "*Kernel*: `dem-bench-kernel` on the relaxed state, the force evaluation alone, and its loads and\n"
                "stores alone: the same traversal, prefetches, transposed record loads, spring loads and stores\n"
                "and force stores, without the arithmetic. Where the second grows with N, the data's way from\n"
                "memory is what grows, not the work. *Tile 4 times*: the force evaluation tile by tile (512 particles,\n"
                "consecutive in kernel order), each tile evaluated 4 times in a row, per evaluation: the best case of\n"
                "temporal blocking (several steps over one part of the box while its data are in cache), before\n"
                "any bookkeeping such a scheme needs (docs/notes/2026-12-performance-experiments.md, \"Temporal blocking, measured\").\n"
                "*LAMMPS*: stock LAMMPS on one rank, the relaxed files, the same\n"
                "marginal cost, interleaved with dem-sim's runs in each repetition. Each repetition goes round all\n"
                f"the sizes, relaxed and sheared, in turn (best of {reps} per entry), so that a slow phase of the\n"
                "VM costs every row one repetition rather than one row all of them.\n\n"
                "| N | relaxed: steps s | ns per particle-step | LAMMPS: ns per particle-step | LAMMPS over dem-sim | "
                "sheared: steps s | ns per particle-step | "
                "list builds per 1000 steps | peak memory per particle [bytes] | kernel: force evaluation [ns] | "
                "kernel: its loads and stores alone [ns] | kernel: each tile 4 times in a row [ns] |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for s in scaling:
            f.write(f"| {s['N']} | {s['steps']} | {s['ns']:.1f} | {s['peer_ns']:.1f} | {s['peer_ns'] / s['ns']:.2f} | "
                    f"{s['sheared_steps']} | {s['sheared_ns']:.1f} | "
                    f"{s['builds_per_1000']:.2f} | {s['bytes']:.0f} | {s['kernel_ns']:.1f} | {s['loads_ns']:.1f} | "
                    f"{s['reuse_ns']:.1f} |\n")
        ladder = sorted(((float(k[len("dependent_load_ns_"):-2]), v) for k, v in memory.items()
                         if k.startswith("dependent_load_ns_")))
        f.write("\nWhat this machine's memory gave one thread just after (`dem-bench-machine --memory`): a load that\n"
                "depends on the one before took " + ", ".join(f"{v:.0f} ns at {mb:g} MB" for mb, v in ladder) +
                f" of working set, and a large array streamed at {memory['streaming_read_GBs']:.0f} GB/s. Where "
                "the load time jumps, the last cache ends: a system whose step touches more than that (several hundred "
                "bytes per particle, see below) runs at the memory's pace, and so does LAMMPS.\n")
        f.write("\n## Only the effects a scene calls for (one thread, phi = 0.80, rate 1e-4, dem-sim alone)\n\n"
                "Each combination of effects (attraction, damping, friction, Lees-Edwards image terms, stress\n"
                "sampling) is its own compiled kernel, chosen once at set-up. The dry scene runs the kernel without\n"
                "attraction code (`NoCohesion` instantiation); the second row is a separate build that has no\n"
                "attraction code at all. In every repetition each variant runs right after a dry reference run on\n"
                "the same CPU; \"over dry\" is the median over the repetitions of that pair's ratio (> 1: faster\n"
                "than dry), ps/s the best run.\n\n"
                "| scene | ps/s | over dry |\n|---|---|---|\n")
        for name, ps, over_dry in effect_rows:
            f.write(f"| {name} | {ps:.3g} | {over_dry:.2f} |\n")
        default_wall = 600.0
        f.write(f"\n## Output cost (one thread, N = {n}, {output['steps']} steps)\n\n"
                f"- one checkpoint (full state, springs, neighbour-list record, commit with fsync and rename): "
                f"{1e3 * output['per_ckpt']:.1f} ms; at the default cadence (every {default_wall:.0f} s of wall "
                f"time) that is {100 * output['per_ckpt'] / default_wall:.4f} % of the run\n"
                + (f"- one snapshot frame: {1e3 * output['per_frame']:.1f} ms" if output['per_frame'] > 5e-5 else
                   "- one snapshot frame: below the noise of this measurement (8 frames added no measurable time)")
                + f"; the default writes frames only at the start and end of a run, so their share vanishes for "
                  f"runs longer than this {output['steps']}-step one\n")
        f.write("\n" + targets_section(rows, scaling, effect_rows))
        f.write(WHERE_THE_TIME_GOES)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
