#!/usr/bin/env python3
"""Mutation test of the run-file reader: corrupted, truncated and foreign files must give a clear
one-line error and a non-zero exit from every tool that reads them, never a crash, a hang or a
silently wrong answer.

Each mutant is a small valid run file with random bytes flipped, a block zeroed, or its tail cut;
and two disks put at one position (exactly equal, and +0 against -0) are refused by name.
Every tool that reads run files (dem-export, dem-log, dem-sim --verify, dem-sim --restart) is run
on it; the check fails on any signal (segfault, abort), time-out, or multi-line/unnamed error.

Usage: mutate_reader.py BUILD_DIR [--workdir DIR] [--mutants N] [--seed S]
"""
import os
import random
import shutil
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402


def options(ap):
    ap.add_argument("--mutants", type=int, default=150, help="damaged copies of the valid file")
    ap.add_argument("--seed", type=int, default=2026)


def main():
    t = setup(__doc__, "reader mutation fuzz", options)
    args, sim, check = t.args, t.sim, t.check
    tools = os.path.dirname(sim)
    r = subprocess.run([sim, "--N", "24", "--phi", "0.8", "--relax-ke", "1e-4", "--attraction", "1e-3",
                        "--shear-rate", "1e-2", "--steps", "60", "--sample-interval", "20", "--frame-interval", "30",
                        "--checkpoint-interval", "30", "--out", "valid.h5", "-q"], capture_output=True, text=True)
    check.require(r.returncode == 0, "dem-sim writes the valid file", r.stderr)
    valid = open("valid.h5", "rb").read()

    # Foreign and structurally wrong files first.
    with h5py.File("foreign.h5", "w") as f:
        f["data"] = [1, 2, 3]
    shutil.copy("valid.h5", "no-state.h5")
    with h5py.File("no-state.h5", "r+") as f:
        del f["checkpoints/state"]
        del f["particles/all/position/value"]
    shutil.copy("valid.h5", "major2.h5")
    with h5py.File("major2.h5", "r+") as f:
        f["h5md/modules/dem2d"].attrs["version"] = [2, 0]
    with open("text.h5", "w") as f:
        f.write("not hdf5 at all\n")
    open("empty.h5", "wb").close()

    rng = random.Random(args.seed)
    mutants = ["foreign.h5", "no-state.h5", "major2.h5", "text.h5", "empty.h5"]
    for k in range(args.mutants):
        data = bytearray(valid)
        kind = k % 3
        if kind == 0:
            for _ in range(rng.randint(1, 16)):
                data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
        elif kind == 1:
            start = rng.randrange(len(data))
            length = rng.randint(8, 4096)
            data[start:start + length] = bytes(min(length, len(data) - start))
        else:
            data = data[:rng.randrange(len(data))]
        name = f"mutant-{k:04d}.h5"
        with open(name, "wb") as f:
            f.write(data)
        mutants.append(name)

    commands = {
        "dem-export": lambda f: [os.path.join(tools, "dem-export"), f, "--frame", "last"],
        "dem-log": lambda f: [os.path.join(tools, "dem-log"), f],
        "dem-sim --verify": lambda f: [sim, "--verify", f],
        "dem-sim --restart": lambda f: [sim, "--restart", f, "--steps", "90", "-q"],
    }
    # What an undamaged read must produce: a success on a mutant is only honest if it says exactly
    # what the valid file says (the damage was in a part that reader does not use).
    shutil.copy("valid.h5", "restart-valid.h5")
    reference = {label: subprocess.run(cmd("valid.h5" if label != "dem-sim --restart" else "restart-valid.h5"),
                                       capture_output=True, text=True).stdout
                 for label, cmd in commands.items()}
    with h5py.File("restart-valid.h5", "r") as f:
        restarted_state = f["checkpoints/state"][-1].tobytes()

    crashes, bad_errors, silent, rejected, accepted = [], [], [], 0, 0
    for name in mutants:
        for label, cmd in commands.items():
            target = name
            if label == "dem-sim --restart":
                target = "restart-" + name
                shutil.copy(name, target)
            try:
                r = subprocess.run(cmd(target), capture_output=True, text=True, errors="replace", timeout=60)
            except subprocess.TimeoutExpired:
                crashes.append(f"{label} {name}: hung")
                continue
            if r.returncode < 0 or r.returncode >= 128:
                crashes.append(f"{label} {name}: killed by signal {-r.returncode if r.returncode < 0 else r.returncode - 128}")
            elif label == "dem-sim --verify" and r.returncode == 4 and "DIFFERS" in r.stdout:
                rejected += 1  # the replay caught the damage
            elif r.returncode != 0:
                rejected += 1
                lines = [l for l in r.stderr.splitlines() if l.strip()]
                if len(lines) != 1 or "error:" not in lines[0] or target not in lines[0]:
                    bad_errors.append(f"{label} {name}: {r.stderr.strip()[:300]!r}")
            else:
                accepted += 1
                if label == "dem-sim --restart":
                    try:
                        with h5py.File(target, "r") as f:
                            same = f["checkpoints/state"][-1].tobytes() == restarted_state
                    except Exception:
                        same = False
                    if not same:
                        silent.append(f"{label} {name}: restarted from damaged data without an error")
                elif r.stdout != reference[label] and label != "dem-log":
                    silent.append(f"{label} {name}: printed something other than the valid file's output")
    for line in crashes + bad_errors + silent:
        check.fail(line)
    for name in ("foreign.h5", "no-state.h5", "major2.h5", "text.h5", "empty.h5"):
        r = subprocess.run(commands["dem-export"](name), capture_output=True, text=True)
        if not check(r.returncode != 0, f"{name} is rejected by dem-export"):
            crashes.append(name)
    # Two disks at one point (what a zeroed block reads back as): refused, naming both ids; +0 and
    # -0 are one point. Particles 3 and 7 (storage indices; ids 4 and 8) of the last frame.
    for label, x3, x7 in (("equal", None, None), ("signed-zero", 0.0, -0.0)):
        name = f"same-position-{label}.h5"
        shutil.copy("valid.h5", name)
        with h5py.File(name, "r+") as f:
            pos = f["particles/all/position/value"]
            row = pos[-1]
            if x3 is not None:
                row[3, 0], row[7, 0] = x3, x7
            row[7, :2] = row[3, :2] if x3 is None else (x7, row[3, 1])
            pos[-1] = row
            ids = f["particles/all/id"][()]
        r = subprocess.run(commands["dem-export"](name), capture_output=True, text=True)
        check(r.returncode != 0 and "same position" in r.stderr and f"id {ids[3]} and {ids[7]}" in r.stderr
              and len(r.stderr.strip().splitlines()) == 1,
              f"two disks at one position ({label}) refused, both ids named: {r.stderr.strip()[:160]}")
    check(not (crashes or bad_errors or silent),
          f"{len(mutants)} files x {len(commands)} readers: {rejected} clean rejections, {accepted} reads of "
          f"undamaged parts, {len(crashes)} crashes, {len(bad_errors)} unclear errors, {len(silent)} silent corruptions")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
