#!/usr/bin/env python3
"""dem-profile as a user drives it, checked against the run's own observables and an independent
implementation.

* For a short sheared run with frames (and their pairs, schema 1.5), the y-mean of the contact
  part of sigma_xy(y) equals the window mean, over the same frames, of the stored contact shear
  stress (shear_stress - shear_stress_kinetic) to round-off: the branch-vector spreading keeps the
  virial exactly, the Lees-Edwards images included.
* rho(y), phi(y), V_x(y) and sigma_xy_kinetic(y) equal the README's definition computed here
  with numpy from the frames (h5py): the particles assigned to the fine nodes y_a = ylo + a h_f
  (h_f = h / ceil(16 h / w)) by linear weights (np.add.at), each node spread into the cells by the
  exact cell fractions of the Gaussian kernel (width w, cut at 3w; a dense node-to-cell matrix
  from erf, images moving with vx -+ shear_velocity), V_x at a particle the linear interpolant of
  the nodes' point sums (a dense node-to-node matrix of psi); the y-mean of phi is the run's
  packing fraction and that of dV_x/dy the shear rate; the kinetic part's y-mean differs from the
  run's kinetic stress (V_x binned in 2 d0 slabs) by a printed amount.
* The checks: sigma_xy_uniformity is std/|mean| of the profile; the band widths are consistent.
* --csv rows, --width/--points, several files; bad input: a window without frames, a bad width or
  point count, a file without pairs (null stress with a note; --require-pairs refuses it).

Usage: check_profile.py BUILD_DIR [--workdir DIR]
"""
import csv
import io
import json
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

ERF = np.vectorize(math.erf)
CUT = 3.0  # the cutoff in kernel widths (README)


def cumulative(u, w):
    """The truncated, renormalised Gaussian's CDF."""
    e = math.erf(CUT / math.sqrt(2.0))
    inside = 0.5 + 0.5 * ERF(np.clip(u, -CUT * w, CUT * w) / (math.sqrt(2.0) * w)) / e
    return np.where(u <= -CUT * w, 0.0, np.where(u >= CUT * w, 1.0, inside))


def density(u, w):
    e = math.erf(CUT / math.sqrt(2.0))
    return np.where(np.abs(u) < CUT * w, np.exp(-0.5 * (u / w) ** 2) / (math.sqrt(2 * math.pi) * w * e), 0.0)


def cic(y, ylo, hf, nodes):
    """Linear weights of points y on the fine nodes: (node, image, weight) arrays for the two
    line nodes floor(t), floor(t) + 1, t = (y - ylo) / hf; image = line node // nodes."""
    t = (y - ylo) / hf
    s = np.floor(t)
    f = t - s
    line = np.stack([s, s + 1.0]).astype(np.int64)
    weight = np.stack([1.0 - f, f])
    return line % nodes, line // nodes, weight


def reference(path, window, w, n):
    """rho, jx, phi and the kinetic sigma_xy profiles (window-summed), the kinetic xy mean and the
    stored contact and kinetic shear stress, over the frames of the window."""
    with h5py.File(path, "r") as f:
        steps = f["observables/strain/step"][()]
        strain = dict(zip(steps, f["observables/strain/value"][()]))
        stress = dict(zip(f["observables/shear_stress/step"][()], f["observables/shear_stress/value"][()]))
        kin = dict(zip(f["observables/shear_stress_kinetic/step"][()],
                       f["observables/shear_stress_kinetic/value"][()]))
        fsteps = f["particles/all/position/step"][()]
        frames = [k for k, s in enumerate(fsteps) if window[0] <= strain[s] <= window[1]]
        m = f["particles/all/mass"][()]
        radius = 0.5 * f["particles/all/diameter"][()]
        g = f["particles/all"]
        ylo = g["box"].attrs["origin_y"]
        acc = {"rho": 0.0, "jx": 0.0, "phi": 0.0, "kxy": 0.0}
        kinetic, contact, stored_kinetic = [], [], []
        for k in frames:
            edges = g["box/edges/value"][k]
            lx, ly = edges[0, 0], edges[1, 1]
            u = g["box/lees_edwards/shear_velocity/value"][k]
            pos, vel = g["position/value"][k], g["velocity/value"][k]
            y, vx, vy = pos[:, 1], vel[:, 0], vel[:, 1]
            h = ly / n
            per = math.ceil(16.0 * h / w * (1 - 1e-12))
            nodes = n * per
            hf = ly / nodes
            ya = ylo + hf * np.arange(nodes)
            e = ylo + h * np.arange(n + 1)
            node, image, weight = cic(y, ylo, hf, nodes)

            def deposit(q, shift=None):
                """q per particle onto the nodes; shift: q's change per image (momentum)."""
                d = np.zeros(nodes)
                val = q[None, :] * weight if shift is None else (q[None, :] - image * shift[None, :]) * weight
                np.add.at(d, node.ravel(), val.ravel())
                return d

            dm, dmv = deposit(m), deposit(m * vx, m * u)
            darea = deposit(math.pi * radius ** 2)
            images = range(-3, 4)
            # node -> cell: cell[t][k, a] = the exact fraction of node a's image t in cell k
            cell = {t: np.diff(cumulative(e[:, None] - (ya[None, :] + t * ly), w), axis=0) for t in images}
            acc["rho"] = acc["rho"] + sum(cell[t] @ dm for t in images) / (lx * h)
            acc["jx"] = acc["jx"] + sum(cell[t] @ (dmv + t * u * dm) for t in images) / (lx * h)
            acc["phi"] = acc["phi"] + sum(cell[t] @ darea for t in images) / (lx * h)
            # node -> node point sums, then interpolated to the particles
            point = {t: density(ya[:, None] - (ya[None, :] + t * ly), w) for t in images}
            r_node = sum(point[t] @ dm for t in images)
            j_node = sum(point[t] @ (dmv + t * u * dm) for t in images)
            r_at = (weight * r_node[node]).sum(0)
            j_at = (weight * (j_node[node] + image * u * r_node[node])).sum(0)
            v_at = j_at / r_at
            dkxy = deposit(-m * (vx - v_at) * vy)
            acc["kxy"] = acc["kxy"] + sum(cell[t] @ dkxy for t in images) / (lx * h)
            kinetic.append(-np.sum(m * (vx - v_at) * vy) / (lx * ly))
            s = fsteps[k]
            contact.append(stress[s] - kin[s])
            stored_kinetic.append(kin[s])
    return frames, acc, np.mean(kinetic), np.mean(contact), np.mean(stored_kinetic)


def main():
    t = setup(__doc__, "dem-profile")
    sim, check = t.sim, t.check
    prof = os.path.join(t.build, "tools", "dem-profile")
    rate = 5e-3
    r = run([sim, "-q", "--N", "256", "--phi", "0.80", "--relax-ke", "1e-5", "--shear-rate", str(rate),
             "--strain", "0.5", "--window-start", "0.2", "--window-end", "0.5", "--sample-interval", "50",
             "--frame-interval", "200", "--attraction", "1e-3", "--threads", "1", "--out", "run.h5"])
    check.require(r.returncode == 0, "a short sheared run with frames", r.stderr)
    r = run([prof, "run.h5"])
    check.require(r.returncode == 0, "dem-profile run.h5 runs", r.stderr)
    rec = json.loads(r.stdout)[0]
    n, w = rec["points"], rec["width"]
    check(w == 1.0 and rec["cutoff"] == 3.0 and rec["kernel"] == "gaussian"
          and abs(rec["spacing"] - rec["ly"] / n) < 1e-12 and rec["spacing"] <= 0.5 and rec["note"] is None,
          f"defaults: width 1 d0 cut at 3 d0, {n} points of spacing {rec['spacing']:.4f} <= w/2")

    frames, ref, kinetic, contact, stored_kinetic = reference("run.h5", (0.2, 0.5), w, n)
    check(rec["frames"] == len(frames) and rec["window"] == [0.2, 0.5],
          f"the window is the run's own: {len(frames)} frames")
    nf = len(frames)
    for name, mine in (("rho", ref["rho"] / nf), ("phi", ref["phi"] / nf), ("V_x", ref["jx"] / ref["rho"]),
                       ("sigma_xy_kinetic", ref["kxy"] / nf)):
        got = np.asarray(rec[name])
        err = np.max(np.abs(got - mine)) / np.max(np.abs(mine))
        check(err < 1e-12, f"{name}(y) equals numpy's fine-grid cell averages of the kernel (relative {err:.2g})")
    check(abs(rec["mean"]["phi"] - 0.80) < 1e-12, f"the y-mean of phi is the run's phi ({rec['mean']['phi']:.15f})")
    check(abs(rec["mean"]["shear_rate"] - rate) < 1e-12 * rate,
          f"the y-mean of dV_x/dy is the shear rate ({rec['mean']['shear_rate']:.15g})")
    got = rec["mean"]["sigma_xy_contact"]
    check(abs(got - contact) < 1e-9 * abs(contact),
          f"y-mean of sigma_xy_contact {got:.12g} = the frames' stored contact shear stress {contact:.12g} "
          f"(relative {abs(got - contact) / abs(contact):.2g})")
    got = rec["mean"]["sigma_xy_kinetic"]
    check(abs(got - kinetic) < 1e-12 * max(abs(kinetic), 1e-12),
          f"y-mean of sigma_xy_kinetic {got:.6g} = numpy's about the kernel velocity at each particle; "
          f"the run's (2 d0 slabs) is {stored_kinetic:.6g}")
    check(rec["mean"]["sigma_xy"] > 0 and abs(rec["mean"]["sigma_xy"] - rec["mean"]["sigma_xy_contact"]
                                              - rec["mean"]["sigma_xy_kinetic"]) < 1e-12,
          "sigma_xy > 0 in shear along +x (the paper's sign), the sum of its parts")
    sxy = np.asarray(rec["sigma_xy"])
    spread = np.std(sxy) / abs(np.mean(sxy))
    check(abs(rec["checks"]["sigma_xy_uniformity"] - spread) < 1e-12,
          f"sigma_xy_uniformity is std/|mean| of the profile ({spread:.3g}); "
          f"sigma_yx's is {rec['checks']['sigma_yx_uniformity']:.3g}")
    loc = rec["checks"]["localization"]
    check(0 < loc["w50"] < loc["w90"] <= rec["ly"] and abs(loc["w50_over_ly"] * rec["ly"] - loc["w50"]) < 1e-12,
          f"band widths: 50 % of the jump within {loc['w50_over_ly']:.3f} ly, 90 % within "
          f"{loc['w90_over_ly']:.3f} ly (affine: 0.5, 0.9)")

    r = run([prof, "run.h5", "--csv", "--window", "0.3:0.5", "--width", "2", "--points", "10"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    r2 = run([prof, "run.h5", "--window", "0.3:0.5", "--width", "2", "--points", "10"])
    rec2 = json.loads(r2.stdout)[0]
    check(r.returncode == 0 and len(rows) == 10 and rec2["points"] == 10 and rec2["cutoff"] == 6.0
          and all(abs(float(row["sigma_xy"]) - v) <= 1e-15 * abs(v) for row, v in zip(rows, rec2["sigma_xy"]))
          and list(rows[0].keys())[:3] == ["file", "y", "rho"],
          "--csv: one row per y with the JSON's values; --width 2 --points 10")

    r = run([sim, "-q", "--N", "64", "--phi", "0.8", "--relax-ke", "1e-5", "--shear-rate", "1e-3", "--strain", "0.1",
             "--window-start", "0", "--window-end", "0.1", "--frame-interval", "100", "--sample-interval", "50",
             "--threads", "1", "--out", "small.h5"])
    r = run([prof, "run.h5", "small.h5"])
    check(r.returncode == 0 and [x["file"] for x in json.loads(r.stdout)] == ["run.h5", "small.h5"],
          "several files: one record each")

    r = run([prof, "run.h5", "--window", "3:4"])
    check(r.returncode == 1 and "run.h5" in r.stderr and "no frame in the window 3 <= strain <= 4" in r.stderr,
          f"a window without frames is named: {r.stderr.strip()}")
    for bad in (["--width", "0"], ["--width", "nan"], ["--points", "0"], ["--window", "x"]):
        r = run([prof, "run.h5"] + bad)
        check(r.returncode == 2 and r.stderr.count("\n") == 1, f"{' '.join(bad)} is bad usage: {r.stderr.strip()}")
    r = run([prof, "missing.h5"])
    check(r.returncode == 1 and "missing.h5" in r.stderr, f"a missing file is named: {r.stderr.strip()}")

    old = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "run-schema-1.4.h5")
    r = run([prof, old, "--window", "0:100"])
    rec = json.loads(r.stdout)[0] if r.returncode == 0 else {}
    check(r.returncode == 0 and rec["sigma_xy"] is None and rec["sigma_xy_contact"] is None
          and rec["sigma_xy_kinetic"] is not None and rec["V_x"] is not None and "no pairs" in rec["note"]
          and rec["checks"]["sigma_xy_uniformity"] is None,
          f"a file without pairs (schema 1.4): the stress is null with a note: {rec.get('note')}")
    r = run([prof, old, "--window", "0:100", "--require-pairs"])
    check(r.returncode == 1 and "run-schema-1.4.h5" in r.stderr and "no pairs" in r.stderr,
          f"--require-pairs refuses it: {r.stderr.strip()}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
