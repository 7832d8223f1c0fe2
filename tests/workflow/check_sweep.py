"""The sweep workflow (workflow/Snakefile, Snakemake 7): bad sweep files refused with one line
before anything runs; `snakemake -n` on the paper's grid lists its jobs and the estimate rule its
core-hours; the small sweep (workflow/sweeps/small.yaml) run locally end to end, with its
segments first stopped by a short time limit (dem-sim's SIGTERM checkpoint, exit 143, the job's
exit 75) and then resumed by a second invocation with --restart to the same bits as an
uninterrupted run of the point and as a fresh `dem-sim` of it; the products (table, statistics,
distributions, profiles, figures, panels) checked; a further invocation does no work. (Slurm:
check_sweep_slurm.py.)

    check_sweep.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import digest, run, setup  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

SNAKEMAKE = shutil.which("snakemake") or "/usr/bin/snakemake"


def snakemake(t, configfile, *extra, timeout=600, cwd=None):
    # Targets and options first: --configfile takes every word after it.
    cmd = [SNAKEMAKE] + list(extra) + ["-s", os.path.join(t.source, "workflow", "Snakefile"),
                                       "--configfile", configfile]
    return run(cmd, timeout=timeout, cwd=cwd)


def write_sweep(path, base, **changes):
    s = yaml.safe_load(open(base))
    for k, v in changes.items():
        if isinstance(v, dict) and isinstance(s.get(k), dict):
            s[k].update(v)
        else:
            s[k] = v
    with open(path, "w") as f:
        yaml.safe_dump(s, f)
    return path


def events(t, path):
    r = run([t.log, path, "--json"])
    return json.loads(r.stdout) if r.returncode == 0 else []


def final_state(path):
    """The last checkpoint's state (positions, velocities, spins, forces, torques), its springs and
    box, and every observable's samples."""
    with h5py.File(path, "r") as f:
        cp = f["checkpoints"]
        n = cp["contact_count"][-1]
        first = cp["contact_first"][-1]
        out = {"step": int(cp["step"][-1]), "state": cp["state"][-1], "box": cp["box"][-1],
               "springs": cp["contact_springs"][first:first + n],
               "spring_ids": cp["contact_ids"][first:first + n]}
        for name in f["observables"]:
            out["obs/" + name] = f[f"observables/{name}/value"][()]
            out["obs-step/" + name] = f[f"observables/{name}/step"][()]
    return out


def same_bits(a, b, skip_first_sample=False):
    """Names of what differs between two final_state()s (empty: the same bits)."""
    bad = []
    for k in a:
        x, y = a[k], b.get(k)
        if y is None:
            bad.append(k)
            continue
        if skip_first_sample and k.startswith("obs") and len(x) == len(y) + 1:
            x = x[1:]  # a fresh run also samples step 0, which a branch does not store
        if not np.array_equal(np.asarray(x), np.asarray(y)):
            bad.append(k)
    return bad


def check_bad_sweeps(t, small):
    cases = [
        ("unknown key", dict(bogus=1), "unknown key 'bogus'"),
        ("unknown run key", dict(run={"strain": 0.5, "window-start": 0.25, "window-end": 0.5,
                                      "straim": 1}), "unknown key 'run.straim'"),
        ("empty grid", dict(grid={"phi": [], "attraction": [0], "shear-rate": [1e-3]}), "empty"),
        ("rate out of range", dict(grid={"phi": [0.8], "attraction": [0], "shear-rate": [0.0]}),
         "grid.shear-rate: 0 out of range"),
        ("phi out of range", dict(grid={"phi": [1.2], "attraction": [0], "shear-rate": [1e-3]}),
         "grid.phi: 1.2 out of range"),
        ("two points, one file", dict(grid={"phi": [0.8, 0.80000000001], "attraction": [0],
                                            "shear-rate": [1e-3]}), "would write the same file"),
        ("two grid blocks, one point", dict(grid=[{"phi": [0.8], "attraction": [0], "shear-rate": [1e-3]},
                                                  {"phi": [0.8, 0.79], "attraction": [0],
                                                   "shear-rate": [1e-3]}]), "would write the same file"),
        ("a bad value in the second block", dict(grid=[{"phi": [0.8], "attraction": [0], "shear-rate": [1e-3]},
                                                       {"phi": [0.8], "attraction": [0.5],
                                                        "shear-rate": [1e-3]}]),
         "grid[1].attraction: 0.5 out of range"),
    ]
    for what, changes, expect in cases:
        path = write_sweep(os.path.join(t.work, "bad.yaml"), small, **changes)
        results = os.path.join(t.work, "bad-results")
        r = snakemake(t, path, "-n", "--config", f"results={results}")
        lines = r.stderr.strip().splitlines()
        t.check(r.returncode == 2 and len(lines) == 1 and lines[0].startswith("sweep: error: ")
                and expect in lines[0] and not os.path.exists(results),
                f"bad sweep file ({what}): one line '{expect}', exit 2, nothing made "
                f"(exit {r.returncode}: {r.stderr.strip()[-300:]!r})")
        c = run(["/usr/bin/python3", os.path.join(t.source, "workflow", "sweep.py"), "check", path])
        t.check(c.returncode == 2 and expect in c.stderr and len(c.stderr.strip().splitlines()) == 1,
                f"sweep.py check refuses it alike ({what})")


def check_paper_grid(t):
    paper = os.path.join(t.source, "workflow", "sweeps", "paper.yaml")
    r = snakemake(t, paper, "-n", "--config", f"results={t.work}/paper-results",
                  f"bin={t.build}/tools", "-j", "2")
    counts = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    t.check(r.returncode == 0 and counts.get("run") == 400 and counts.get("stats") == 400
            and counts.get("dist") == 400 and counts.get("profile") == 400
            and counts.get("prepare") == 100 and counts.get("segment", 0) >= 400
            and counts.get("table") == 1 and counts.get("figure") == 4,
            f"snakemake -n on the paper's grid: 400 runs from 100 preparations, their segments, "
            f"statistics, table and figures ({counts})")
    e = snakemake(t, paper, "estimate", "--config", f"results={t.work}/paper-results",
                  f"bin={t.build}/tools", "-j", "1")
    if not t.check(e.returncode == 0 and "core-hours" in e.stdout and "400 points" in e.stdout,
                   "the estimate rule prints the paper grid's core-hours"):
        print(e.stdout[-2000:] + e.stderr[-2000:])
    print("\n".join(l for l in e.stdout.splitlines() if "core-hours" in l or "points" in l))
    # The validation sweep: a grid of three blocks, their union.
    v = run(["/usr/bin/python3", os.path.join(t.source, "workflow", "sweep.py"), "check",
             os.path.join(t.source, "workflow", "sweeps", "validation.yaml")])
    t.check(v.returncode == 0 and "34 points, 16 preparations" in v.stdout,
            f"the validation sweep's three grid blocks: 12 + 6 + 16 points ({v.stdout.strip()})")


def check_local_sweep(t, small):
    tools = os.path.join(t.build, "tools")
    results = os.path.join(t.work, "results")
    # Pass 1: a time limit of 0.2 s per job and no retries: segments are stopped by SIGTERM
    # (dem-sim checkpoints, exits 143, the job exits 75) and the invocation fails. A segment at rate
    # 1e-3 is 1e5 steps, about 0.6 s on a fast core: 0.2 s stops it whatever the machine.
    short = write_sweep(os.path.join(t.work, "short.yaml"), small, bin=tools, results=results,
                        segment={"strain": 0.25, "hours": 0.25, "timeout": 0.2, "retries": 0})
    full = write_sweep(os.path.join(t.work, "small.yaml"), small, bin=tools, results=results,
                       segment={"strain": 0.25, "hours": 0.25, "retries": 2})
    # Preparations first, so that the short limit falls on the shear segments.
    preps = sorted({p for p in (l.split()[1] for l in run(
        ["/usr/bin/python3", os.path.join(t.source, "workflow", "sweep.py"), "points", full]
    ).stdout.splitlines())})
    r = snakemake(t, full, "-j", "2", *[f"{results}/prepared/{p}.h5" for p in preps])
    t.check.require(r.returncode == 0, "the sweep's preparations run", r.stdout[-3000:] + r.stderr[-3000:])
    r1 = snakemake(t, short, "-j", "2", "--keep-going")
    stopped = []
    for w in sorted(glob.glob(f"{results}/work/phi*.h5")):
        ev = events(t, w)
        if any(e["kind"] == "stopped" and e["detail"].get("reason") == "signal"
               and e["detail"].get("signal") == 15 for e in ev):
            stopped.append(w)
    logs = "".join(open(f).read() for f in glob.glob(f"{results}/logs/segments/*/*.log"))
    t.check(r1.returncode != 0 and stopped and "stopped by its time limit" in logs
            and "(Snakemake retries it) to continue with --restart" in logs,
            f"pass 1 (0.2 s a job): segments stopped by SIGTERM with a checkpoint, the job failed "
            f"with its one line ({len(stopped)} run files stopped)")
    # Pass 2: the sweep's own limit; the stopped points continue from their checkpoints.
    t0 = time.time()
    r2 = snakemake(t, full, "-j", "2")
    t.check.require(r2.returncode == 0, f"pass 2 completes the sweep ({time.time() - t0:.0f} s)",
              r2.stdout[-3000:] + r2.stderr[-4000:])
    sweep = yaml.safe_load(open(full))
    run_keys = []
    for k, v in sorted(sweep["run"].items()):
        if k != "strain":
            run_keys += [f"--{k}", str(v)]
    # The interrupted point against one uninterrupted branch of it and a fresh dem-sim run.
    if stopped:
        w = stopped[0]
        name = os.path.basename(w)[:-3]
        final = f"{results}/runs/{name}.h5"
        ev = events(t, final)
        t.check(sum(e["kind"] == "restarted" for e in ev) >= 2
                and any(e["kind"] == "stopped" and e["detail"].get("signal") == 15 for e in ev),
                f"{name}: its run file records the SIGTERM stop and the restarts that continued it")
        phi, a, rate = (float(name.split("_")[i][len(p):]) for i, p in ((0, "phi"), (1, "a"), (2, "rate")))
        prep = glob.glob(f"{results}/prepared/phi{name.split('_')[0][3:]}_N256_seed1_rate{name.split('_')[2][4:]}.h5")[0]
        ref = os.path.join(t.work, "reference-branch.h5")
        rb = run([t.sim, "--restart", prep, "--from-checkpoint", "0", "--out", ref, "--steps", "-1",
                  "--strain", "0.5", "--change", "--attraction", repr(a), "--shear-rate", repr(rate),
                  "--threads", "1", "-q"] + run_keys)
        fresh = os.path.join(t.work, "reference-fresh.h5")
        rf = run([t.sim, "--N", "256", "--phi", repr(phi), "--seed", "1", "--attraction", repr(a),
                  "--shear-rate", repr(rate), "--strain", "0.5", "--threads", "1", "-q",
                  "--out", fresh] + run_keys)
        if t.check(rb.returncode == 0 and rf.returncode == 0, "the reference runs of the point"):
            got = final_state(final)
            diff = same_bits(got, final_state(ref))
            t.check(not diff, f"{name}: interrupted, resumed and segmented, the same bits as one "
                              f"uninterrupted branch (final checkpoint, springs, every sample) {diff[:4]}")
            diff = same_bits(final_state(fresh), got, skip_first_sample=True)
            t.check(not diff, f"{name}: and as a fresh `dem-sim --N 256 --phi {phi:g} --attraction "
                              f"{a:g} --shear-rate {rate:g} --strain 0.5` {diff[:4]}")
    # The products.
    points = sorted(os.path.basename(p)[:-3] for p in glob.glob(f"{results}/runs/*.h5"))
    t.check(len(points) == 8, f"8 run files ({len(points)})")
    table = open(f"{results}/table.csv").read().splitlines()
    head = table[0].split(",")
    rows = [dict(zip(head, l.split(","))) for l in table[1:]]
    t.check(len(rows) == 8 and all(r["complete"] == "1" for r in rows)
            and {(float(r["phi"]), float(r["attraction"]), float(r["shear-rate"])) for r in rows}
            == {(p, a, g) for p in (0.78, 0.8) for a in (0, 1e-3) for g in (1e-3, 5e-3)},
            "table.csv: one complete row per point of the grid")
    ok = True
    for p in points:
        s = json.load(open(f"{results}/stats/{p}.json"))
        rec = s[0] if isinstance(s, list) else s
        d = json.load(open(f"{results}/dist/{p}.json"))
        drec = d[0] if isinstance(d, list) else d
        pr = json.load(open(f"{results}/profiles/{p}.json"))
        ok &= rec["window"] == [0.25, 0.5] and rec["samples"] > 0
        ok &= drec["frames"] >= 5 and pr is not None
    t.check(ok, "stats, dist and profiles of every point: the window 0.25:0.5, samples and frames")
    pngs = glob.glob(f"{results}/figures/*.png")
    t.check(len(pngs) == 4 + 4 + 4 and all(open(f, "rb").read(8) == b"\x89PNG\r\n\x1a\n" for f in pngs)
            and len(glob.glob(f"{results}/figures/*.pdf")) == 8,
            f"figures: 4 from the table, 4 distributions, 4 panels, PNGs ({len(pngs)})")
    # A further invocation does no work and changes no file.
    products = sorted(f for f in glob.glob(f"{results}/**/*", recursive=True) if os.path.isfile(f))
    before = {f: digest(f) for f in products if not f.endswith(".log")}
    r3 = snakemake(t, full, "-j", "2")
    n = snakemake(t, full, "-n")
    after = {f: digest(f) for f in before}
    t.check(r3.returncode == 0 and "Nothing to be done" in r3.stdout + r3.stderr
            and "Nothing to be done" in n.stdout + n.stderr and before == after,
            "a second invocation does no work and leaves every file as it was")


def main():
    t = setup(__doc__, "Sweep workflow", source=True)
    t.check.require(os.path.exists(SNAKEMAKE), f"snakemake is installed ({SNAKEMAKE})")
    small = os.path.join(t.source, "workflow", "sweeps", "small.yaml")
    check_bad_sweeps(t, small)
    check_paper_grid(t)
    check_local_sweep(t, small)
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
