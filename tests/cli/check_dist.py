#!/usr/bin/env python3
"""dem-dist as a user drives it, checked against an independent implementation.

* For a short sheared run with frames, the pooled PDFs of p_i/p_rms and tau_i/tau_rms (each frame
  by its own rms over all particles) and the CDF of |omega_i|/(rate/2) equal the same histograms
  computed here with numpy from the frames (h5py) of the window, and the median lies where the
  pooled values put it (within one bin of the CDF).
* The PDFs integrate to the fraction of values inside their range; the window defaults to the
  run's; --csv gives rows file,quantity,x,value.
* Bad input: a window without frames names it; an unsheared run is refused (no rate to scale the
  spin by); a malformed --window is bad usage.

Usage: check_dist.py BUILD_DIR [--workdir DIR]
"""
import csv
import io
import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

RANGE, BINS, SPIN_RANGE, SPIN_BINS = 6.0, 120, 20.0, 2000  # as documented (README)


def main():
    t = setup(__doc__, "dem-dist")
    sim, check = t.sim, t.check
    dist = os.path.join(t.build, "tools", "dem-dist")
    rate = 5e-3
    r = run([sim, "-q", "--N", "256", "--phi", "0.80", "--relax-ke", "1e-5", "--shear-rate", str(rate),
             "--strain", "0.5", "--window-start", "0.2", "--window-end", "0.5", "--sample-interval", "50",
             "--frame-interval", "200", "--attraction", "1e-3", "--threads", "1", "--out", "run.h5"])
    check.require(r.returncode == 0, "a short sheared run with frames", r.stderr)
    r = run([dist, "run.h5"])
    check.require(r.returncode == 0, "dem-dist run.h5 runs", r.stderr)
    rec = json.loads(r.stdout)[0]

    with h5py.File("run.h5", "r") as f:
        steps = f["observables/strain/step"][()]
        strain = dict(zip(steps, f["observables/strain/value"][()]))
        frames = [k for k, s in enumerate(f["particles/all/position/step"][()]) if 0.2 <= strain[s] <= 0.5]
        p = f["particles/all/pressure/value"][frames]
        tau = f["particles/all/torque/value"][frames]
        omega = f["particles/all/omega/value"][frames]
    p_norm = (p / np.sqrt(np.mean(p ** 2, axis=1, keepdims=True))).ravel()
    t_norm = (tau / np.sqrt(np.mean(tau ** 2, axis=1, keepdims=True))).ravel()
    w_norm = (np.abs(omega) / (rate / 2)).ravel()
    edges = np.linspace(-RANGE, RANGE, BINS + 1)
    spin_edges = np.linspace(0.0, SPIN_RANGE, SPIN_BINS + 1)

    check(rec["frames"] == len(frames) and rec["window"] == [0.2, 0.5] and rec["particles"] == 256,
          f"the window is the run's own: {len(frames)} frames of 256 disks")
    for name, values in (("pressure_pdf", p_norm), ("torque_pdf", t_norm)):
        counts, _ = np.histogram(values, edges)
        mine = np.asarray(rec[name]["density"]) * rec[name]["bin_width"] * rec[name]["values"]
        check(np.max(np.abs(mine - counts)) <= 1.0 and rec[name]["values"] == values.size
              and rec[name]["below"] == np.sum(values < -RANGE),
              f"{name}: the counts of every bin agree with numpy's (largest difference "
              f"{np.max(np.abs(mine - counts)):.3g})")
        inside = np.sum(np.asarray(rec[name]["density"])) * rec[name]["bin_width"]
        check(abs(inside - np.mean((values >= -RANGE) & (values < RANGE))) < 1e-12,
              f"{name} integrates to the fraction inside its range ({inside:.6f})")
    counts, _ = np.histogram(w_norm, spin_edges)
    cdf = (np.cumsum(counts) + 0.0) / w_norm.size
    check(np.max(np.abs(np.asarray(rec["spin_cdf"]["cdf"]) - cdf)) <= 1.0 / w_norm.size,
          "spin_cdf agrees with numpy's cumulative histogram")
    median = np.median(w_norm)
    check(abs(rec["spin_cdf"]["median"] - median) <= SPIN_RANGE / SPIN_BINS,
          f"the median |omega|/(rate/2) {rec['spin_cdf']['median']:.4f} is numpy's {median:.4f} within a bin")

    r = run([dist, "run.h5", "--csv", "--window", "0.3:0.5"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    kinds = {row["quantity"] for row in rows}
    check(r.returncode == 0 and kinds == {"pressure_pdf", "torque_pdf", "spin_cdf", "spin_median"}
          and len(rows) == 2 * BINS + SPIN_BINS + 1, "--csv: rows file,quantity,x,value")

    r = run([dist, "run.h5", "--window", "3:4"])
    check(r.returncode == 1 and "no frame in the window 3 <= strain <= 4" in r.stderr,
          f"a window without frames is named: {r.stderr.strip()}")
    r = run([sim, "-q", "--N", "64", "--phi", "0.8", "--relax-ke", "1e-5", "--shear-rate", "0", "--steps", "10",
             "--window-start", "0", "--window-end", "1", "--out", "still.h5"])
    r = run([dist, "still.h5"])
    check(r.returncode == 1 and "still.h5" in r.stderr and "sheared" in r.stderr,
          f"an unsheared run is refused: {r.stderr.strip()}")
    r = run([dist, "run.h5", "--window", "x"])
    check(r.returncode == 2, "a malformed window is bad usage")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
