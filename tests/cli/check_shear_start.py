#!/usr/bin/env python3
"""The start of shear (scene key shear-start), as a user drives it.

* shear-start = affine: frame 0 holds v_x = rate (y - y_c), v_y = 0 and omega = -rate/2 for every
  disk, bit for bit, with y_c = sum m_i y_i / sum m_i summed in id order (as documented); the total
  momentum is zero to rounding and the sample of step 0 has Omega = 1 to rounding. The key is in
  /parameters, in the shear-started event and in dem-sim's summary.
* shear-start = rest (the default): frame 0 is at rest.
* A restart continues an affine run bit for bit (the final checkpoint equals that of a run that
  never stopped); a restart that names another start is refused (the key is fixed for the run).
* --from-lammps: rest keeps the data file's velocities and spins, affine replaces them.
* Bad input: an unknown start is one line naming the key and the two values, exit 2.

Usage: check_shear_start.py BUILD_DIR [--workdir DIR]
"""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

RATE = 1e-2
BASE = ["-q", "--N", "128", "--phi", "0.80", "--attraction", "1e-3", "--shear-rate", str(RATE), "--relax-ke", "1e-4",
        "--sample-interval", "50", "--frame-interval", "100", "--threads", "1"]


def affine(x_y_mass):
    """The documented profile, its sums in id order (plain float additions, as the C++ does)."""
    y, mass = x_y_mass
    total, moment = 0.0, 0.0
    for m, yi in zip(mass, y):
        total += float(m)
        moment += float(m) * float(yi)
    y_c = moment / total
    return np.array([RATE * (float(yi) - y_c) for yi in y])


def main():
    t = setup(__doc__, "shear start")
    sim, export, check = t.sim, t.export, t.check
    r = run([sim] + BASE + ["--steps", "200", "--shear-start", "affine", "--checkpoint-interval", "100",
                            "--out", "affine.h5"])
    check.require(r.returncode == 0, "an affine start runs", r.stderr)
    with h5py.File("affine.h5", "r") as f:
        y = f["particles/all/position/value"][0][:, 1]
        v = f["particles/all/velocity/value"][0]
        omega = f["particles/all/omega/value"][0]
        mass = f["particles/all/mass"][()]
        start_attr = f["parameters"].attrs["shear-start"]
        start_attr = start_attr.decode() if isinstance(start_attr, bytes) else start_attr
        kinds = [k.decode() for k in f["events/kind"][()]]
        details = [d.decode() for d in f["events/detail"][()]]
        spin0 = f["observables/mean_spin_ratio/value"][0]
        final_affine = f["checkpoints/state"][-1]
    check(np.array_equal(v[:, 0], affine((y, mass))) and np.all(v[:, 1] == 0.0),
          "frame 0: v_x = rate (y - y_c), v_y = 0, bit for bit")
    check(np.all(omega == -RATE / 2), "frame 0: omega = -rate/2 for every disk")
    momentum = float(np.sum(mass * v[:, 0]))
    check(abs(momentum) < 1e-12 * float(np.sum(mass)), f"the total momentum is zero to rounding ({momentum:.2g})")
    check(abs(spin0 - 1.0) < 1e-14, f"Omega of step 0 is 1 to rounding ({spin0!r})")
    started = details[kinds.index("shear-started")]
    check(start_attr == "affine" and '"start":"affine"' in started,
          f"/parameters@shear-start and the shear-started event name it ({started})")
    s = run([sim] + [a for a in BASE if a != "-q"] + ["--steps", "20", "--shear-start", "affine", "--out", "loud.h5"])
    check("shear start: affine" in s.stdout, "dem-sim's summary says how shear started")

    r = run([sim] + BASE + ["--steps", "200", "--out", "rest.h5"])
    with h5py.File("rest.h5", "r") as f:
        at_rest = not f["particles/all/velocity/value"][0].any() and not f["particles/all/omega/value"][0].any()
        rest_attr = f["parameters"].attrs["shear-start"]
    check(r.returncode == 0 and at_rest and (rest_attr in ("rest", b"rest")), "the default start is at rest")

    # Restart: an affine run stopped at step 100 and continued ends as the run that never stopped.
    r = run([sim] + BASE + ["--steps", "100", "--shear-start", "affine", "--out", "split.h5"])
    r2 = run([sim, "--restart", "split.h5", "--steps", "200", "-q"])
    with h5py.File("split.h5", "r") as f:
        final_split = f["checkpoints/state"][-1]
    check(r.returncode == 0 and r2.returncode == 0 and np.array_equal(final_split, final_affine),
          "a restart continues the affine run bit for bit")
    r = run([sim, "--restart", "split.h5", "--steps", "300", "--shear-start", "rest", "-q"])
    check(r.returncode != 0 and "shear-start" in r.stderr, f"a restart naming another start is refused: "
          f"{r.stderr.strip()[:160]}")

    # From a LAMMPS data file: rest keeps its velocities, affine replaces them.
    r = run([export, "affine.h5", "--format", "lammps-data", "--out", "moving.data"])
    check.require(r.returncode == 0, "a data file with velocities", r.stderr)
    for start in ("rest", "affine"):
        r = run([sim, "-q", "--from-lammps", "moving.data", "--shear-rate", str(RATE), "--steps", "10",
                 "--sample-interval", "10", "--threads", "1", "--shear-start", start, "--out", f"lmp-{start}.h5"])
        check.require(r.returncode == 0, f"--from-lammps with shear-start = {start}", r.stderr)
    with h5py.File("affine.h5", "r") as f:
        last_v = f["checkpoints/state"][-1][:, 2:5]
    with h5py.File("lmp-rest.h5", "r") as f:
        v_rest = np.column_stack([f["particles/all/velocity/value"][0][:, :2], f["particles/all/omega/value"][0]])
    with h5py.File("lmp-affine.h5", "r") as f:
        y = f["particles/all/position/value"][0][:, 1]
        v_aff = f["particles/all/velocity/value"][0]
        mass = f["particles/all/mass"][()]
    check(np.allclose(v_rest, last_v, rtol=0, atol=1e-15), "rest keeps the data file's velocities and spins")
    check(np.array_equal(v_aff[:, 0], affine((y, mass))), "affine replaces them with the affine profile")

    r = run([sim] + BASE + ["--steps", "10", "--shear-start", "sideways", "--out", "bad.h5"])
    check(r.returncode == 2 and "shear-start = sideways: must be rest or affine" in r.stderr
          and len(r.stderr.strip().splitlines()) == 1 and not os.path.exists("bad.h5"),
          f"an unknown start is one line, exit 2: {r.stderr.strip()}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
