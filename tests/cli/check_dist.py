#!/usr/bin/env python3
"""dem-dist as a user drives it, checked against an independent implementation.

* For a short sheared run with frames, the pooled PDFs of p_i/p_rms and tau_i/tau_rms (each frame
  by its own rms over all particles) and the CDF of |omega_i|/(rate/2) equal the same histograms
  computed here with numpy from the frames (h5py) of the window, and the median lies where the
  pooled values put it (within one bin of the CDF).
* The PDFs integrate to the fraction of values inside their range; the window defaults to the
  run's; --csv gives rows file,quantity,x,value.
* From the frames' pairs (schema 1.5): the PDFs of F_n/<F_n> and |F_t|/<F_n> over the contacts
  (F_c > 0; each frame by its own mean normal force), the mobilisation |F_t|/(mu |F_n|), the
  Coulomb fraction of each frame and the normal-force PDF of each pair type equal numpy's from
  /pairs; --by-species gives species PDFs that add up to the whole; a 1.4 file gives no contact
  distributions (and a note), and --require-pairs refuses it.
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
NORMAL, TANGENTIAL, MOBILISATION = (-2.0, 10.0, 240), (0.0, 6.0, 120), (0.0, 1.05, 105)
COULOMB_TOLERANCE = 1e-6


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

    check_contacts(check, rec, frames)
    r = run([dist, "run.h5", "--by-species"])
    check.require(r.returncode == 0, "dem-dist --by-species runs", r.stderr)
    sp = json.loads(r.stdout)[0]
    for name in ("pressure_pdf", "torque_pdf"):
        whole = np.asarray(sp[name]["density"]) * sp[name]["values"]
        parts = sum(np.asarray(sp["species"][s][name]["density"]) * sp["species"][s][name]["values"]
                    for s in ("1", "2"))
        check(np.max(np.abs(whole - parts)) < 1e-9 * max(1.0, whole.max()),
              f"{name}: the two species' counts add up to the whole")
    with h5py.File("run.h5", "r") as f:
        species = dict(zip(f["particles/all/id"][()], f["particles/all/species"][()]))
    for pair_type, want in (("1-1", 2), ("1-2", 3), ("2-2", 4)):
        h = sp["contacts"]["normal_force_pdf_by_pair_type"][pair_type]
        n_type = sum(1 for t in CONTACT_TYPES if species[t[0]] + species[t[1]] == want)
        check(h["values"] == n_type, f"normal_force_pdf of pair type {pair_type}: {n_type} contacts")

    r = run([dist, "run.h5", "--csv", "--window", "0.3:0.5"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    kinds = {row["quantity"] for row in rows}
    want = {"pressure_pdf", "torque_pdf", "spin_cdf", "spin_median", "normal_force_pdf", "tangential_force_pdf",
            "mobilisation_pdf", "coulomb_fraction", "coulomb_fraction_error"}
    check(r.returncode == 0 and kinds == want
          and len(rows) == 2 * BINS + SPIN_BINS + 1 + NORMAL[2] + TANGENTIAL[2] + MOBILISATION[2] + 2,
          f"--csv: rows file,quantity,x,value ({sorted(kinds)})")

    sample14 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "run-schema-1.4.h5")
    r = run([dist, sample14, "--window", "0:1"])
    old = json.loads(r.stdout)[0] if r.returncode == 0 else {}
    check(r.returncode == 0 and old.get("contacts", 0) is None and "no pairs" in old.get("note", ""),
          "a 1.4 file: particle distributions, no contact distributions, and a note")
    r = run([dist, sample14, "--window", "0:1", "--require-pairs"])
    check(r.returncode == 1 and "schema 1.4" in r.stderr, f"--require-pairs refuses it: {r.stderr.strip()}")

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


CONTACT_TYPES = []  # (id_i, id_j) of every pooled contact, for the pair-type counts


def check_contacts(check, rec, frames):
    """The contact distributions against numpy's, from /pairs of the same frames."""
    fn_all, ft_all, mob_all, fractions = [], [], [], []
    with h5py.File("run.h5", "r") as f:
        mu = f["parameters"].attrs["mu"]
        for t in frames:
            a, n = f["pairs/first"][t], f["pairs/count"][t]
            ids, normal, tangential = f["pairs/ids"][a:a + n], f["pairs/normal"][a:a + n], f["pairs/tangential"][a:a + n]
            contact = normal[:, 0] > 0
            fn = normal[contact, 0] + normal[contact, 1]
            ft = np.hypot(tangential[contact, 0], tangential[contact, 1])
            fn_all.append(fn / fn.mean())
            ft_all.append(ft / fn.mean())
            mob_all.append(ft / (mu * np.abs(fn)))
            fractions.append(np.mean(ft >= (1 - COULOMB_TOLERANCE) * mu * np.abs(fn)))
            CONTACT_TYPES.extend((int(i), int(j)) for i, j in ids[contact])
    c = rec["contacts"]
    for name, values, (lo, hi, bins) in (("normal_force_pdf", np.concatenate(fn_all), NORMAL),
                                         ("tangential_force_pdf", np.concatenate(ft_all), TANGENTIAL),
                                         ("mobilisation_pdf", np.concatenate(mob_all), MOBILISATION)):
        counts, _ = np.histogram(values, np.linspace(lo, hi, bins + 1))
        mine = np.asarray(c[name]["density"]) * c[name]["bin_width"] * c[name]["values"]
        check(np.max(np.abs(mine - counts)) <= 1.0 and c[name]["values"] == values.size
              and c[name]["above"] == np.sum(values >= hi),
              f"{name}: the counts of every bin agree with numpy's ({values.size} contacts)")
    fraction = np.mean(fractions)
    check(abs(c["coulomb_fraction"]["mean"] - fraction) < 1e-12 and c["coulomb_fraction"]["frames"] == len(frames)
          and 0.0 < fraction < 1.0 and c["coulomb_fraction"]["error"] > 0,
          f"the Coulomb fraction {fraction:.4f} +- {c['coulomb_fraction']['error']:.4f} is numpy's mean over "
          f"{len(frames)} frames")


if __name__ == "__main__":
    sys.exit(main())
