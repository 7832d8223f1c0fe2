#!/usr/bin/python3
"""Do two builds of dem2d write the same bits? The check every refactor must pass.

Runs a set of scenes (dry, cohesive, frictionless, two threads, a large adaptive-skin system, a
restart, a branch with a recorded change, a start from a LAMMPS data file) with the dem-sim of
each build, in the same folder (paths are stored), and compares the run files with h5diff, every
dataset and attribute, except the events' wall-clock times (they differ between any two runs) and
their JSON details, which are compared as JSON values (key order and numbers' values, not the
spacing). The --verify and dem-log --json outputs are compared too. Exit status 0 when everything
is identical. Every scene names its thread count (/parameters@threads records it, and the default
became the CPUs of the affinity mask on 2026-12-22).

Usage: compare-builds.py OLD_BUILD NEW_BUILD [--workdir DIR] [--quick]
  OLD_BUILD, NEW_BUILD: build folders holding tools/dem-sim (e.g. a worktree of the previous
  main built beside this one).
"""
import argparse
import os
import shutil
import subprocess
import sys

SCENES = {
    "dry": "--N 512 --phi 0.80 --shear-rate 1e-3 --steps 3000 --sample-interval 100 "
    "--frame-interval 1000 --checkpoint-interval 1000 --threads 1",
    "cohesive-2threads": "--N 512 --phi 0.78 --attraction 1e-3 --shear-rate 5e-3 --steps 3000 "
    "--sample-interval 250 --frame-interval 1500 --threads 2 --seed 7",
    "frictionless": "--N 400 --phi 0.82 --mu 0 --attraction 1e-4 --shear-rate 1e-3 --steps 2000 "
    "--sample-interval 200 --threads 1",
    "large-adaptive-skin": "--N 32768 --phi 0.80 --relax-ke 1e-5 --shear-rate 1e-3 --steps 400 "
    "--sample-interval 200 --threads 2",
}


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"compare-builds: {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")
    return r.stdout


def produce(build, workdir, quick):
    """All products of one build, by name, in workdir."""
    sim = os.path.join(build, "tools", "dem-sim")
    export = os.path.join(build, "tools", "dem-export")
    log = os.path.join(build, "tools", "dem-log")
    os.makedirs(workdir, exist_ok=True)
    files = []
    for name, args in SCENES.items():
        if quick and name == "large-adaptive-skin":
            continue
        out = os.path.join(workdir, name + ".h5")
        run([sim, "-q", "--out", out] + args.split())
        files.append(out)
    # A run stopped at step 1500 and restarted to 3000; a branch from checkpoint 1 at a new rate.
    part = os.path.join(workdir, "restarted.h5")
    run([sim, "-q", "--out", part] + SCENES["dry"].replace("--steps 3000", "--steps 1500").split())
    run([sim, "-q", "--restart", part, "--steps", "3000"])
    files.append(part)
    branch = os.path.join(workdir, "branch.h5")
    run([sim, "-q", "--restart", part, "--from-checkpoint", "1", "--out", branch, "--threads", "1",
         "--change",
         "--shear-rate", "2e-3", "--steps", "2500"])
    files.append(branch)
    data = os.path.join(workdir, "dry-last.data")
    run([export, os.path.join(workdir, "dry.h5"), "--format", "lammps-data", "--out", data])
    lammps = os.path.join(workdir, "from-lammps.h5")
    run([sim, "-q", "--from-lammps", data, "--out", lammps, "--shear-rate", "1e-3", "--steps",
         "1000", "--sample-interval", "100", "--threads", "1"])
    files.append(lammps)
    texts = {}
    for f in files:
        texts[os.path.basename(f) + " --verify"] = run([sim, "--verify", f])
        texts[os.path.basename(f) + " dem-log"] = run([log, f, "--json"])
    return files, texts


def as_floats(value):
    """A parsed JSON value with every number a float (0 and 0.0 are the same value)."""
    if isinstance(value, dict):
        return {k: as_floats(v) for k, v in value.items()}
    if isinstance(value, list):
        return [as_floats(v) for v in value]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    return value


def without_wall_clock(text):
    """dem-log --json output as values, in key order, with the wall-clock values left out."""
    import json
    events = json.loads(text)
    for e in events:
        e.pop("wall_clock", None)
    return json.dumps(as_floats(events))


def same_event_details(old, new):
    """The events' JSON details of two run files are the same values in the same key order."""
    import json
    import h5py
    with h5py.File(old, "r") as fo, h5py.File(new, "r") as fn:
        do, dn = fo["events/detail"][()], fn["events/detail"][()]
    if len(do) != len(dn):
        return False
    for x, y in zip(do, dn):
        x, y = as_floats(json.loads(x.decode() or "{}")), as_floats(json.loads(y.decode() or "{}"))
        if json.dumps(x) != json.dumps(y):
            print(f"  event detail {x} != {y}")
            return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old_build")
    ap.add_argument("new_build")
    ap.add_argument("--workdir", default="compare-builds")
    ap.add_argument("--quick", action="store_true", help="leave out the 32768-disk scene")
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    rundir = os.path.join(a.workdir, "run")
    products = {}
    for side, build in (("old", a.old_build), ("new", a.new_build)):
        files, texts = produce(build, rundir, a.quick)
        os.rename(rundir, os.path.join(a.workdir, side))
        files = [os.path.join(a.workdir, side, os.path.basename(f)) for f in files]
        products[side] = (files, texts)
    (old_files, old_texts), (new_files, new_texts) = products["old"], products["new"]
    failures = 0
    for old, new in zip(old_files, new_files):
        r = subprocess.run(["h5diff", "-c", "--exclude-path", "/events/wall_clock",
                            "--exclude-path", "/events/detail", old, new],
                           capture_output=True, text=True)
        same = r.returncode == 0 and same_event_details(old, new)
        failures += not same
        print(("identical " if same else "DIFFERENT ") + os.path.basename(old))
        if not same:
            print(r.stdout[:2000])
    for key in old_texts:
        o, n = old_texts[key], new_texts[key]
        if key.endswith("dem-log"):
            o, n = without_wall_clock(o), without_wall_clock(n)
        same = o == n
        failures += not same
        print(("identical " if same else "DIFFERENT ") + key)
    print(f"{len(old_files)} run files and {len(old_texts)} outputs compared, {failures} differ")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
