#!/usr/bin/env python3
"""Signals at every phase, and killed preparations, as on a batch system at its time limit.

* SIGTERM at random moments of a run (its preparation, set-up, shear steps, frames and checkpoints
  being written) takes effect within TERM_BOUND seconds and exits 143 (or 0, when the run had
  finished); `--restart` then ends, restarted as often as it takes, in a file whose frames, samples
  and final checkpoint are bit-identical to an uninterrupted run's, the preparation included.
* SIGKILL during the preparation, after a wall-clock relaxation checkpoint (--checkpoint-wall
  0.3): the file holds the preparation so far, and `--restart` ends at the same prepared state and
  the same run, bit for bit.

Usage: check_signals.py BUILD_DIR [--workdir DIR] [--terms K] [--seed S]
"""
import os
import random
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

TERM_BOUND = 1.0  # seconds from the signal to the exit (the issue: about a second at N = 8192)
SCENE = ["--N", "512", "--phi", "0.80", "--steps", "20000", "--shear-rate", "1e-3",
         "--sample-interval", "250", "--frame-interval", "500", "--checkpoint-interval", "1000",
         "--threads", "1"]  # without -q: progress lines on stderr, the summary on stdout


def trajectory(path):
    """Frames, samples and the final checkpoint's state and springs: what must be bit-identical."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.startswith(("particles", "observables")):
                out[name] = obj[()]
        f.visititems(visit)
        cp = f["checkpoints"]
        k = cp["step"].shape[0] - 1
        first, count = int(cp["contact_first"][k]), int(cp["contact_count"][k])
        out["final state"] = cp["state"][k]
        out["final springs"] = cp["contact_springs"][first:first + count]
        out["final step"] = cp["step"][k]
        out["relaxation steps"] = f["parameters"].attrs["prepared-relaxation-steps"]
    return out


def same(a, b):
    return a.keys() == b.keys() and all(
        np.asarray(a[k]).tobytes() == np.asarray(b[k]).tobytes() for k in a)


def main():
    t = setup(__doc__, "signals", arguments=lambda ap: (
        ap.add_argument("--terms", type=int, default=6, help="SIGTERMs at random moments"),
        ap.add_argument("--seed", type=int, default=2026)))
    sim, check, args = t.sim, t.check, t.args
    rng = random.Random(args.seed)

    # The reference run without -q: its summary gives the shear run's length, its progress lines
    # (stderr) mark the shear run's start, so that signals can be aimed at each phase.
    r = run([sim] + SCENE + ["--out", "reference.h5"])
    shear = re.search(r"^shear: \d+ steps, .*?, ([0-9.]+) s \(", r.stdout, re.M)
    whole = re.search(r"whole run ([0-9.]+) s", r.stdout)
    check.require(r.returncode == 0 and shear and whole,
                  f"the uninterrupted run ({whole and whole.group(1)} s, its shear run "
                  f"{shear and shear.group(1)} s)", r.stdout + r.stderr)
    shear_s, whole_s = float(shear.group(1)), float(whole.group(1))
    prep_s = whole_s - shear_s
    reference = trajectory("reference.h5")

    # SIGTERM at random moments, then restarts until the run is done. The first signal of an even
    # k falls at a random moment of the preparation, of an odd k at a random moment of the shear
    # run (after its first progress line: set-up done, frames and checkpoints being written); the
    # restarts' signals fall anywhere. Aimed so, neither phase is left to chance on a loaded
    # machine (CI once sent all 6 into the preparation, which is 7/8 of the run).
    late, phases = [], {"preparation": 0, "shear": 0, "done": 0}
    for k in range(args.terms):
        out = f"term-{k}.h5"
        cmd = [sim] + SCENE + ["--out", out]
        aim = "shear" if k % 2 else "preparation"
        for attempt in range(6):
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            if attempt == 0 and aim == "shear":
                for line in p.stderr:  # the shear run's first progress line
                    if line.startswith("shear:"):
                        break
                time.sleep(rng.uniform(0.0, 0.5 * shear_s))
            else:
                time.sleep(rng.uniform(0.05, 0.9 * prep_s if attempt == 0 else whole_s))
            sent = time.monotonic()
            p.send_signal(signal.SIGTERM)
            stdout, stderr = p.communicate(timeout=60)
            took = time.monotonic() - sent
            if took > TERM_BOUND:
                late.append(f"{out}: {took:.2f} s")
            if p.returncode == 0:
                phases["done"] += 1
                break
            detail = "" if p.returncode == 143 else ": " + stderr.strip()[-200:]
            check(p.returncode == 143, f"{out}: SIGTERM exits 143 ({p.returncode}{detail})")
            phases["preparation" if "in the preparation" in stdout else "shear"] += 1
            cmd = [sim, "--restart", out, "-q", "--threads", "1"]
        else:
            check.fail(f"{out}: still not done after 6 signals")
            continue
        check(same(reference, trajectory(out)),
              f"{out}: interrupted and restarted, bit-identical to the uninterrupted run")
    check(not late, f"every SIGTERM took effect within {TERM_BOUND} s (late: {late})")
    check(phases["preparation"] > 0 and phases["shear"] > 0,
          f"signals fell in the preparation and in the shear run: {phases}")

    # SIGKILL during the preparation, after a wall-clock relaxation checkpoint.
    out = "killed.h5"
    p = subprocess.Popen([sim] + SCENE + ["--out", out, "--checkpoint-wall", "0.3"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(rng.uniform(0.8, max(0.9, min(1.6, 0.7 * prep_s))))  # after a checkpoint, in the preparation
    p.kill()
    p.wait()
    with h5py.File(out, "r") as f:
        checkpoints = f["preparation/checkpoints/step"].shape[0] if "preparation" in f else 0
        begun = "particles" in f
    check(checkpoints > 0 and not begun,
          f"SIGKILL during the preparation leaves its wall-clock checkpoints ({checkpoints}) and no run")
    r = run([sim, "--restart", out, "-q", "--threads", "1"])
    check(r.returncode == 0 and same(reference, trajectory(out)),
          f"the restart of the killed preparation ends bit-identical to the uninterrupted run {r.stderr.strip()[:200]}")
    events = run([t.log, out, "--json"]).stdout
    check('"preparation-checkpoint"' in events and '"phase":"preparation"' in events
          and '"prepared"' in events, "its events record the relaxation checkpoints, the restart and the end of the preparation")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
