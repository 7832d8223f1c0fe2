#!/usr/bin/env python3
"""dem-corr as a user drives it, checked against an independent numpy implementation.

* For a short sheared run with frames (its offsets non-zero), the radial pair sums of every field
  equal a numpy O(N^2) pair sum over the frames of the window (h5py) that bins each pair by the
  real length of its grid displacement in the sheared frame (the README's definition): the pair
  counts exactly, C(r) to round-off.
* Against a numpy pair sum by the real distance (Lees-Edwards minimum image), each bin's pair
  count and sum lie within the grid's bound: the pairs within delta = sqrt((hx + s hy)^2 + hy^2)
  (s = |offset| / Ly, largest over the frames) of the bin's edges.
* The torque sign by network distance: shell 1's frame mean equals the mean of the in-run C_tau
  (/observables/torque_sign_correlation) at the frames' steps, and every shell equals a numpy
  breadth-first search on each frame's contacts (/pairs, F_c > 0).
* --csv rows file,field,quantity,x,y,value; --map; several files give one record each.
* Bad input: an unknown field (exit 2, the fields listed), --network on a 1.3 file (exit 1,
  names the file and says it has no contact pairs), a window without frames.

Usage: check_corr.py BUILD_DIR [--workdir DIR]
"""
import csv
import io
import json
import math
import os
import sys
from collections import deque

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
CELL = 0.5


def fast_size(n):
    """The smallest m >= n without a prime factor above 7 (dem-corr's grid sizes)."""
    m = n
    while True:
        r = m
        for p in (2, 3, 5, 7):
            while r % p == 0:
                r //= p
        if r == 1:
            return m
        m += 1


def window_frames(f, lo, hi):
    strain = dict(zip(f["observables/strain/step"][()], f["observables/strain/value"][()]))
    steps = f["particles/all/position/step"][()]
    return [k for k, s in enumerate(steps) if lo <= strain[s] <= hi]


def frame_values(f, k, field, lx, ly, ylo):
    p = "particles/all/"
    if field == "spin":
        v = [f[p + "omega/value"][k]]
    elif field == "torque":
        v = [f[p + "torque/value"][k]]
    elif field == "pressure":
        v = [f[p + "pressure/value"][k]]
    else:
        pos, vel = f[p + "position/value"][k], f[p + "velocity/value"][k]
        rate = f[p + "box/lees_edwards/shear_velocity/value"][k] / ly
        v = [vel[:, 0] - rate * (pos[:, 1] - (ylo + ly / 2)), vel[:, 1]]
    return [x - x.mean() for x in v]


def pair_sums(h5, frames, field, nbins, dr):
    """Per bin: sums and counts of ordered pairs i != j, by grid displacement and by real distance;
    the slack of the bound; <|df|^2>; the largest delta."""
    with h5py.File(h5, "r") as f:
        box = f["particles/all/box"]
        edges = f["particles/all/box/edges/value"][0]
        lx, ly = float(edges[0][0]), float(edges[1][1])
        xlo, ylo = box.attrs["origin_x"], box.attrs["origin_y"]
        mx, my = fast_size(math.ceil(lx / CELL)), fast_size(math.ceil(ly / CELL))
        hx, hy = lx / mx, ly / my
        out = {k: np.zeros(nbins) for k in ("gs", "gn", "rs", "rn", "ss", "sn")}
        square, count, max_s = 0.0, 0, 0.0
        for k in frames:
            pos = f["particles/all/position/value"][k]
            x, y = pos[:, 0], pos[:, 1]
            off = math.fmod(f["particles/all/box/lees_edwards/offset/value"][k], lx)
            o = off - lx if off >= lx / 2 else off
            s = abs(o) / ly
            max_s = max(max_s, s)
            delta = math.hypot(hx + s * hy, hy)
            v = frame_values(f, k, field, lx, ly, ylo)
            prod = sum(np.outer(c, c) for c in v)
            square += sum(float(np.sum(c * c)) for c in v)
            count += len(x)
            off_diag = ~np.eye(len(x), dtype=bool)
            # By grid displacement in the sheared frame.
            xi = (x - xlo) - o * ((y - ylo) / ly)
            a = np.mod(np.floor(xi / hx + 0.5).astype(np.int64), mx)
            b = np.mod(np.floor((y - ylo) / hy + 0.5).astype(np.int64), my)
            da = np.mod(a[:, None] - a[None, :], mx)
            db = np.mod(b[:, None] - b[None, :], my)
            db = np.where(2 * db >= my, db - my, db)
            gy = db * hy
            gx = da * hx + o * (gy / ly)
            gx = gx - lx * np.floor(gx / lx + 0.5)
            rg = np.sqrt(gx * gx + gy * gy)
            # By real distance: y folded first, then x (the engine's separation).
            dy = y[:, None] - y[None, :]
            dx = x[:, None] - x[None, :]
            up, down = dy > ly / 2, dy < -ly / 2
            dy = np.where(up, dy - ly, np.where(down, dy + ly, dy))
            dx = np.where(up, dx - o, np.where(down, dx + o, dx))
            dx = np.where(dx > lx / 2, dx - lx, np.where(dx < -lx / 2, dx + lx, dx))
            r = np.sqrt(dx * dx + dy * dy)
            for arr, key in ((rg, "g"), (r, "r")):
                sel = off_diag & (arr < nbins * dr)
                bins = (arr[sel] / dr).astype(np.int64)
                out[key + "s"] += np.bincount(bins, prod[sel], nbins)
                out[key + "n"] += np.bincount(bins, None, nbins)
            for bi in range(nbins):
                near = off_diag & ((np.abs(r - bi * dr) <= delta) | (np.abs(r - (bi + 1) * dr) <= delta))
                out["ss"][bi] += np.sum(np.abs(prod[near]))
                out["sn"][bi] += np.sum(near)
        return out, square / count, (lx, ly, hx, hy, max_s)


def shells_numpy(h5, frames, shells):
    sums, pairs, frame_c1 = np.zeros(shells + 1), np.zeros(shells + 1), []
    with h5py.File(h5, "r") as f:
        first, cnt = f["pairs/first"][()], f["pairs/count"][()]
        ids_all, normal = f["pairs/ids"], f["pairs/normal"]
        pid = f["particles/all/id"][()]
        for k in frames:
            tau = f["particles/all/torque/value"][k]
            sg = np.sign(tau).astype(int)
            ids = ids_all[first[k]:first[k] + cnt[k]]
            fc = normal[first[k]:first[k] + cnt[k], 0]
            index = {int(i): n for n, i in enumerate(pid)}
            adj = [[] for _ in tau]
            for (i, j), c in zip(ids, fc):
                if c > 0:
                    adj[index[int(i)]].append(index[int(j)])
                    adj[index[int(j)]].append(index[int(i)])
            fs, fp = np.zeros(shells + 1), np.zeros(shells + 1)
            for s in range(len(tau)):
                depth = {s: 0}
                q = deque([s])
                while q:
                    u = q.popleft()
                    if depth[u] == shells:
                        continue
                    for w in adj[u]:
                        if w not in depth:
                            depth[w] = depth[u] + 1
                            q.append(w)
                            if w > s:
                                fs[depth[w]] += sg[s] * sg[w]
                                fp[depth[w]] += 1
            sums += fs
            pairs += fp
            frame_c1.append(fs[1] / fp[1])
    return sums[1:] / pairs[1:], pairs[1:], frame_c1


def main():
    t = setup(__doc__, "dem-corr")
    sim, check = t.sim, t.check
    corr = os.path.join(t.build, "tools", "dem-corr")
    r = run([sim, "-q", "--N", "200", "--phi", "0.80", "--relax-ke", "1e-5", "--shear-rate", "5e-3",
             "--strain", "0.4", "--window-start", "0.2", "--window-end", "0.4", "--sample-interval", "50",
             "--frame-interval", "1000", "--frame-strain", "0", "--attraction", "1e-3", "--threads", "1",
             "--out", "run.h5"])
    check.require(r.returncode == 0, "a short sheared run with frames and pairs", r.stderr)
    with h5py.File("run.h5", "r") as f:
        frames = window_frames(f, 0.2, 0.4)
        offsets = f["particles/all/box/lees_edwards/offset/value"][frames]
        steps = f["particles/all/position/step"][frames]
        obs = dict(zip(f["observables/torque_sign_correlation/step"][()],
                       f["observables/torque_sign_correlation/value"][()]))
    check.require(len(frames) >= 3 and np.all(offsets > 0), f"{len(frames)} frames in the window, offsets > 0")

    for field in ("spin", "torque", "pressure", "nonaffine-velocity"):
        r = run([corr, "run.h5", "--field", field])
        check.require(r.returncode == 0, f"dem-corr --field {field} runs", r.stderr)
        rec = json.loads(r.stdout)[0]
        nbins = len(rec["r"])
        mine, m2, (lx, ly, hx, hy, max_s) = pair_sums("run.h5", frames, field, nbins, rec["dr"])
        check(rec["frames"] == len(frames) and rec["field"] == field and rec["window"] == [0.2, 0.4]
              and nbins == int(min(lx, ly) / 2 / CELL), f"{field}: {len(frames)} frames, {nbins} bins")
        check(abs(rec["mean_square"] - m2) <= 1e-12 * m2, f"{field}: <|df|^2> is numpy's")
        check(rec["pairs_r"] == list(mine["gn"]),
              f"{field}: the pair counts by grid displacement are numpy's, exactly")
        c_np = np.where(mine["gn"] > 0, mine["gs"] / np.maximum(mine["gn"], 1) / m2, np.nan)
        c_me = np.array([np.nan if c is None else c for c in rec["C_r"]])
        diff = np.nanmax(np.abs(c_me - c_np))
        check(np.array_equal(np.isnan(c_me), np.isnan(c_np)) and diff < 1e-9,
              f"{field}: C(r) is numpy's grid pair sum to round-off (largest difference {diff:.2g})")
        trusted = min(ly / 2 - hy, lx / 2 - (hx + max_s * hy))
        ok = True
        for b in range(nbins):
            if (b + 1) * rec["dr"] > trusted:
                continue
            sum_me = rec["pairs_r"][b] * (0 if c_me[b] != c_me[b] else c_me[b]) * m2
            ok &= abs(rec["pairs_r"][b] - mine["rn"][b]) <= mine["sn"][b]
            ok &= abs(sum_me - mine["rs"][b]) <= mine["ss"][b] + 1e-9 * m2
        check(ok, f"{field}: every bin's pairs and pair sum lie within the grid's bound of the pair "
                  f"sum by real distance (delta up to {math.hypot(hx + max_s * hy, hy):.3f})")

    r = run([corr, "run.h5", "--field", "torque", "--network", "--map"])
    check.require(r.returncode == 0, "dem-corr --field torque --network --map runs", r.stderr)
    rec = json.loads(r.stdout)[0]
    net = rec["torque_sign_by_network_distance"]
    c_tau = np.mean([obs[s] for s in steps])
    check(net["shell"] == [1, 2, 3, 4, 5] and abs(net["frame_mean"][0] - c_tau) < 1e-12,
          f"shell 1's frame mean {net['frame_mean'][0]:.6f} is the in-run C_tau at the frames, {c_tau:.6f}")
    c_np, p_np, frame_c1 = shells_numpy("run.h5", frames, 5)
    check(list(p_np) == net["pairs"] and np.allclose(net["C"], c_np, rtol=0, atol=1e-14),
          f"every shell is numpy's breadth-first search: C = {np.round(c_np, 4).tolist()}")
    check(max(abs(a - obs[s]) for a, s in zip(frame_c1, steps)) < 1e-14,
          "frame by frame, numpy's shell 1 on /pairs is the in-run C_tau")
    m = rec["map"]
    check(len(m["C"]) == len(m["dy"]) and all(len(row) == len(m["dx"]) for row in m["C"])
          and m["dx"][0] == -(len(m["dx"]) // 2) * rec["grid"]["hx"], "--map: rows dy, columns dx")

    r = run([corr, "run.h5", "run.h5", "--field", "spin", "--csv", "--window", "0.3:0.4"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    check(r.returncode == 0 and rows and set(rows[0]) == {"file", "field", "quantity", "x", "y", "value"}
          and {row["quantity"] for row in rows} >= {"C_r", "pairs_r", "correlation_length", "mean_square",
                                                    "torque_sign_shell"},
          "--csv: rows file,field,quantity,x,y,value")
    r = run([corr, "run.h5", "run.h5", "--field", "spin"])
    check(r.returncode == 0 and len(json.loads(r.stdout)) == 2, "two files: two records")

    r = run([corr, "run.h5", "--field", "velocity"])
    check(r.returncode == 2 and "spin, torque, pressure, nonaffine-velocity" in r.stderr
          and len(r.stderr.strip().splitlines()) == 1, f"an unknown field is bad usage: {r.stderr.strip()}")
    r = run([corr, "run.h5"])
    check(r.returncode == 2 and "no --field" in r.stderr, "no field is bad usage")
    old = os.path.join(DATA, "run-schema-1.3.h5")
    r = run([corr, old, "--field", "torque", "--network", "--window", "0:100"])
    check(r.returncode == 1 and old in r.stderr and "no pairs (schema 1.3;" in r.stderr
          and len(r.stderr.strip().splitlines()) == 1, f"--network on a 1.3 file: {r.stderr.strip()}")
    r = run([corr, old, "--field", "torque", "--window", "0:100"])
    check(r.returncode == 0 and json.loads(r.stdout)[0]["torque_sign_by_network_distance"] is None,
          "without --network a 1.3 file gives its C(r) and no shells (null)")
    r = run([corr, "run.h5", "--field", "spin", "--window", "3:4"])
    check(r.returncode == 1 and "no frame in the window 3 <= strain <= 4" in r.stderr,
          f"a window without frames is named: {r.stderr.strip()}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
