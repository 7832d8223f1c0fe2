#!/usr/bin/python3
"""What a user would otherwise write: dem-dist's distributions and dem-corr's spin C(r) in numpy.

dist: per frame, the rows /particles/all/{pressure,torque,omega}/value[k] and
/pairs/{normal,tangential}[first[k]:first[k]+count[k]], then the same histograms as dem-dist
(README, "Distributions of a run"): p/p_rms and tau/tau_rms (each frame's rms over all particles)
on [-6, 6) in 120 bins, |omega|/(rate/2) on [0, 20) in 2000 bins (CDF and median interpolated
within a bin), and over the contacts (F_c > 0) F_n/<F_n> on [-2, 10) in 240 bins, |F_t|/<F_n> on
[0, 6) in 120 bins and |F_t|/(mu |F_n|) on [0, 1.05) in 105 bins (<F_n> the frame's mean over its
contacts).

corr: the spin correlation C(r) = sum_{i != j, |r_ij| in bin} df_i df_j / pairs / <df^2>,
df_i = omega_i - <omega>_frame, by an exact O(N^2) pair sum in numpy (blocks of rows against all
particles; ordered pairs, as dem-corr counts them), with the Lees-Edwards minimum image as the
engine's separation takes it (dy folded into [-ly/2, ly/2) shifting dx by the offset, then dx into
[-lx/2, lx/2)), bins of --dr up to min(lx, ly)/2. It is the direct sum that dem-corr's grid
approximates (within the grid bound of the README), so C(r) agrees with dem-corr's to that bound,
not bit for bit. At N = 8192 a frame costs seconds, so --corr-frames takes a subset of the frames
(evenly spaced) and the report gives seconds per frame, to be multiplied by the frames.

Usage: numpy_reference.py RUN.h5 [--what dist|corr|both] [--window A:B] [--corr-frames 3]
                          [--dr 0.5] [--json OUT.json]
Prints one JSON object: wall and CPU seconds of the loop in this process (dist: all frames; corr:
the subset and per frame) and the results.
"""
import argparse
import json
import time

import h5py
import numpy as np

G = "/particles/all"


class Histogram:
    def __init__(self, lo, hi, bins):
        self.lo, self.hi, self.bins = lo, hi, bins
        self.counts = np.zeros(bins)
        self.below = self.above = self.total = 0

    def add(self, v):
        self.total += v.size
        self.below += int(np.count_nonzero(v < self.lo))
        self.above += int(np.count_nonzero(v >= self.hi))
        inside = v[(v >= self.lo) & (v < self.hi)]
        b = np.minimum(((inside - self.lo) / self.width()).astype(np.int64), self.bins - 1)
        self.counts += np.bincount(b, minlength=self.bins)

    def width(self):
        return (self.hi - self.lo) / self.bins

    def density(self):
        return self.counts / (self.total * self.width()) if self.total else self.counts * 0

    def cdf(self):
        return (self.below + np.cumsum(self.counts)) / self.total

    def quantile(self, q):
        target, run = q * self.total, self.below
        for b, c in enumerate(self.counts):
            if run + c >= target and c > 0:
                return self.lo + (b + (target - run) / c) * self.width()
            run += c
        return float("nan")


def frame_strains(f):
    strain_of = dict(zip(f["/observables/strain/step"][:], f["/observables/strain/value"][:]))
    return [strain_of.get(int(s)) for s in f[G + "/position/step"][:]]


def parameter(f, name):
    v = f["/parameters"].attrs[name]
    return float(v.decode() if isinstance(v, bytes) else v)


def window_frames(f, lo, hi):
    return [k for k, s in enumerate(frame_strains(f)) if s is not None and lo <= s <= hi]


def dist(path, lo, hi):
    t0, c0 = time.perf_counter(), time.process_time()
    with h5py.File(path, "r") as f:
        frames = window_frames(f, lo, hi)
        half_rate = 0.5 * abs(parameter(f, "shear-rate"))
        mu = parameter(f, "mu")
        first, count = f["/pairs/first"][:], f["/pairs/count"][:]
        pres, torq, omeg = (f[G + "/" + n + "/value"] for n in ("pressure", "torque", "omega"))
        normal, tang = f["/pairs/normal"], f["/pairs/tangential"]
        h = {"pressure_pdf": Histogram(-6, 6, 120), "torque_pdf": Histogram(-6, 6, 120),
             "spin_cdf": Histogram(0, 20, 2000), "normal_force_pdf": Histogram(-2, 10, 240),
             "tangential_force_pdf": Histogram(0, 6, 120),
             "mobilisation_pdf": Histogram(0, 1.05, 105)}
        coulomb = []
        for k in frames:
            p, t, w = pres[k], torq[k], omeg[k]
            p_rms, t_rms = np.sqrt(np.mean(p * p)), np.sqrt(np.mean(t * t))
            if p_rms > 0:  # as dem-dist: a frame without pressures (or torques) adds none
                h["pressure_pdf"].add(p / p_rms)
            if t_rms > 0:
                h["torque_pdf"].add(t / t_rms)
            h["spin_cdf"].add(np.abs(w) / half_rate)
            a, n = int(first[k]), int(count[k])
            fn2, ft2 = normal[a:a + n], tang[a:a + n]
            c = fn2[:, 0] > 0
            fn = fn2[c, 0] + fn2[c, 1]
            ft = np.hypot(ft2[c, 0], ft2[c, 1])
            mean_fn = fn.mean() if fn.size else 0.0
            if mean_fn > 0:
                h["normal_force_pdf"].add(fn / mean_fn)
                h["tangential_force_pdf"].add(ft / mean_fn)
            cap = mu * np.abs(fn)
            h["mobilisation_pdf"].add(ft[cap > 0] / cap[cap > 0])
            coulomb.append(float(np.mean(ft >= (1 - 1e-6) * cap)) if fn.size else float("nan"))
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    out = {name: hist.density().tolist() for name, hist in h.items() if name != "spin_cdf"}
    out["spin_cdf"] = h["spin_cdf"].cdf().tolist()
    out["spin_median"] = h["spin_cdf"].quantile(0.5)
    out["coulomb_fraction_mean"] = float(np.nanmean(coulomb))
    return {"seconds": seconds, "cpu_seconds": cpu, "frames": len(frames), "result": out}


def spin_correlation(path, lo, hi, subset, dr, block=512):
    with h5py.File(path, "r") as f:
        frames = window_frames(f, lo, hi)
        pick = sorted(set(np.linspace(0, len(frames) - 1, subset).round().astype(int)))
        chosen = [frames[i] for i in pick]
        xlo, ylo = (float(f[G + "/box"].attrs[a]) for a in ("origin_x", "origin_y"))
        t0, c0 = time.perf_counter(), time.process_time()
        sums = counts = None
        sq, nall = 0.0, 0
        for k in chosen:
            pos = f[G + "/position/value"][k]
            w = f[G + "/omega/value"][k]
            edges = f[G + "/box/edges/value"][k]
            o = float(f[G + "/box/lees_edwards/offset/value"][k])
            lx, ly = float(edges[0, 0]), float(edges[1, 1])
            nb = int(np.floor(min(lx, ly) / 2 / dr))
            if sums is None:
                sums, counts = np.zeros(nb), np.zeros(nb)
            x, y = pos[:, 0] - xlo, pos[:, 1] - ylo
            df = w - w.mean()
            n = x.size
            for a in range(0, n, block):
                dx = x[a:a + block, None] - x[None, :]
                dy = y[a:a + block, None] - y[None, :]
                up, down = dy >= 0.5 * ly, dy < -0.5 * ly
                dy[up] -= ly
                dx[up] -= o
                dy[down] += ly
                dx[down] += o
                dx -= lx * np.floor(dx / lx + 0.5)
                b = (np.hypot(dx, dy) / dr).astype(np.int64)
                keep = b < nb
                b = b[keep]
                counts += np.bincount(b, minlength=nb)[:nb]
                prod = np.outer(df[a:a + block], df)[keep]
                sums += np.bincount(b, weights=prod, minlength=nb)[:nb]
            counts[0] -= n  # the self terms, i = j at r = 0
            sums[0] -= float(df @ df)
            sq += float(df @ df)
            nall += n
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    c = sums / np.where(counts > 0, counts, np.nan) / (sq / nall)
    r = (np.arange(c.size) + 0.5) * dr
    return {"seconds": seconds, "frames": len(chosen), "window_frames": len(frames),
            "seconds_per_frame": seconds / len(chosen), "cpu_seconds_per_frame": cpu / len(chosen),
            "method": "exact O(N^2) numpy pair sum",
            "result": {"r": r.tolist(), "C_r": [None if np.isnan(v) else v for v in c]}}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--what", choices=("dist", "corr", "both"), default="both")
    ap.add_argument("--window", default="0:1e9", help="strain window A:B (default: every frame)")
    ap.add_argument("--corr-frames", type=int, default=3)
    ap.add_argument("--dr", type=float, default=0.5)
    ap.add_argument("--json", help="also write the JSON here")
    a = ap.parse_args()
    lo, hi = (float(v) for v in a.window.split(":"))
    out = {}
    if a.what in ("dist", "both"):
        out["dist"] = dist(a.run, lo, hi)
    if a.what in ("corr", "both"):
        out["corr"] = spin_correlation(a.run, lo, hi, a.corr_frames, a.dr)
    text = json.dumps(out)
    print(text)
    if a.json:
        with open(a.json, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
