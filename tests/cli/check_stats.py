#!/usr/bin/env python3
"""dem-stats as a user drives it, checked against an independent implementation.

* For a short sheared run, every observable's mean over the window equals the mean of the in-run
  samples in [START, END] (read with h5py), and its standard error, blocks and plateau flag equal
  those of the Flyvbjerg-Petersen blocking written here again in numpy.
* --csv gives one row per file with the documented columns; several files give one record each;
  the default window is each run's window-start:window-end.
* --from-frames on a run whose every sample step is a frame step: the observables recomputed from
  the frames and their pairs have the means, errors and blocks of the in-run samples, to round-off
  (relative 1e-12, with a floor of 1e-12 times the pressure for parts that vanish to round-off).
  A 1.4 file (frames without pairs) is refused with its version named.
* --out FILE (the analysis tools' shared option) writes what standard output would get; the same
  command again leaves the file as it is (exit 0, "up to date"); one that would write other
  contents is refused and the file is kept.
* Bad input: a window without samples names the window and the strain range the file holds; a
  malformed --window is bad usage (exit 2); a .partial working copy and a missing file are refused
  by name; nothing is written.

Usage: check_stats.py BUILD_DIR [--workdir DIR]
"""
import csv
import io
import json
import math
import os
import shutil
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

MIN_BLOCKS = 8


def blocking(x):
    """(mean, error, blocks, block size, plateau) by Flyvbjerg-Petersen, as documented."""
    x = np.asarray([v for v in x if math.isfinite(v)], dtype=float)
    if len(x) == 0:
        return float("nan"), float("nan"), 0, 1, False
    mean = math.fsum(x) / len(x)
    if len(x) < 2:
        return mean, float("nan"), 1, 1, False
    levels, size = [], 1
    while len(x) >= 2:
        n = len(x)
        err = math.sqrt(np.sum((x - x.mean()) ** 2) / (n * (n - 1)))
        levels.append((err, err / math.sqrt(2 * (n - 1)), n, size))
        x = 0.5 * (x[0:n // 2 * 2:2] + x[1:n // 2 * 2:2])
        size *= 2
    chosen, found = 0, False
    for k in range(len(levels) - 1):
        if levels[k + 1][2] < MIN_BLOCKS:
            break
        chosen = k
        if levels[k + 1][0] - levels[k][0] <= levels[k][1]:
            found = True
            break
        chosen = k + 1
    return mean, levels[chosen][0], levels[chosen][2], levels[chosen][3], found


def close(a, b, rel=1e-10):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def main():
    t = setup(__doc__, "dem-stats")
    sim, check = t.sim, t.check
    stats = os.path.join(t.build, "tools", "dem-stats")
    base = ["-q", "--N", "256", "--phi", "0.80", "--relax-ke", "1e-5", "--shear-rate", "5e-3",
            "--sample-interval", "10", "--threads", "1"]
    r1 = run([sim] + base + ["--strain", "1", "--window-start", "0.4", "--window-end", "1",
                             "--out", "a.h5"])
    r2 = run([sim] + base + ["--strain", "0.6", "--window-start", "0.2", "--window-end", "0.6",
                             "--attraction", "1e-3", "--out", "b.h5"])
    check.require(r1.returncode == 0 and r2.returncode == 0, "two short sheared runs", r1.stderr + r2.stderr)

    r = run([stats, "a.h5", "b.h5"])
    check.require(r.returncode == 0, "dem-stats a.h5 b.h5 runs", r.stderr)
    records = json.loads(r.stdout)
    check(len(records) == 2 and [x["file"] for x in records] == ["a.h5", "b.h5"],
          "one JSON record per file, in order")
    for rec, (lo, hi) in zip(records, ((0.4, 1.0), (0.2, 0.6))):
        with h5py.File(rec["file"], "r") as f:
            strain = f["observables/strain/value"][()]
            rows = (strain >= lo) & (strain <= hi)
            bad = []
            for name, got in rec["observables"].items():
                series = f[f"observables/{name}/value"][()][rows]
                mean, err, blocks, size, plateau = blocking(series)
                if not (close(got["mean"], mean) and close(got["error"], err)
                        and got["blocks"] == blocks and got["block_size"] == size
                        and got["plateau"] == plateau):
                    bad.append((name, got, (mean, err, blocks, size, plateau)))
        check(rec["window"] == [lo, hi] and rec["samples"] == int(rows.sum()),
              f"{rec['file']}: the default window is the run's own, {lo}:{hi} ({rec['samples']} samples)")
        check(not bad and len(rec["observables"]) == 21,
              f"{rec['file']}: every mean and error equals the independent blocking {bad[:1]}")

    r = run([stats, "a.h5", "b.h5", "--csv", "--window", "0.3:0.6"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    check(r.returncode == 0 and len(rows) == 2 and rows[0]["window_start"] == "0.29999999999999999"
          and {"shear_stress", "shear_stress_error", "shear_stress_blocks", "N", "phi",
               "attraction", "shear-rate", "samples"} <= set(rows[0])
          and rows[1]["attraction"] == "0.001" and rows[0]["N"] == "256",
          "--csv: one row per file with the documented columns, --window applied")
    check(records[1]["parameters"]["attraction"] == 1e-3 and records[0]["parameters"]["N"] == 256
          and records[0]["parameters"]["shear-rate"] == 5e-3,
          "each record carries the run's parameters, by key")

    # Bad input.
    r = run([stats, "a.h5", "--window", "5:6"])
    check(r.returncode == 1 and "a.h5" in r.stderr and "5 <= strain <= 6" in r.stderr
          and "0 to 1" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          f"a window without samples names it and the file's strain range: {r.stderr.strip()}")
    r = run([stats, "a.h5", "--window", "1-2"])
    check(r.returncode == 2 and "window = 1-2: must be START:END" in r.stderr,
          f"a malformed window is bad usage: {r.stderr.strip()}")
    shutil.copy("a.h5", "a.h5.partial")
    r = run([stats, "a.h5.partial"])
    check(r.returncode == 1 and "working copy" in r.stderr, f"a .partial is refused: {r.stderr.strip()}")
    r = run([stats, "nope.h5"])
    check(r.returncode == 1 and "nope.h5" in r.stderr, f"a missing file is named: {r.stderr.strip()}")
    r = run([stats])
    check(r.returncode == 2 and "no run file" in r.stderr, "no file is bad usage")

    # --out: written once, repeated as a no-op, never replaced by other contents.
    r = run([stats, "a.h5", "--out", "stats.json"])
    text = open("stats.json").read() if os.path.exists("stats.json") else ""
    check(r.returncode == 0 and text == run([stats, "a.h5"]).stdout and r.stdout == "",
          "--out writes what standard output gets, and nothing to standard output")
    r = run([stats, "a.h5", "--out", "stats.json"])
    check(r.returncode == 0 and "up to date" in r.stderr and open("stats.json").read() == text,
          f"the same command again leaves the file as it is: {r.stderr.strip()}")
    r = run([stats, "a.h5", "--window", "0.5:1", "--out", "stats.json"])
    check(r.returncode == 1 and "refusing to overwrite" in r.stderr and open("stats.json").read() == text
          and not os.path.exists("stats.json.partial"),
          f"other contents are refused and the file is kept: {r.stderr.strip()}")

    # Observables from the frames: every sample step a frame step.
    r = run([sim, "-q", "--N", "256", "--phi", "0.80", "--relax-ke", "1e-5", "--shear-rate", "5e-3",
             "--attraction", "1e-3", "--strain", "0.5", "--window-start", "0.2", "--window-end", "0.5",
             "--sample-interval", "200", "--frame-interval", "200", "--frame-strain", "0", "--threads", "1",
             "--out", "frames.h5"])
    check.require(r.returncode == 0, "a run with a frame at every sample", r.stderr)
    samples = json.loads(run([stats, "frames.h5"]).stdout)[0]
    r = run([stats, "frames.h5", "--from-frames"])
    check.require(r.returncode == 0, "dem-stats --from-frames runs", r.stderr)
    frames = json.loads(r.stdout)[0]
    check(frames["source"] == "frames" and samples["source"] == "samples"
          and frames["samples"] == samples["samples"] > 50,
          f"--from-frames pools the {frames['samples']} frames of the window, one per sample")
    floor = 1e-12 * abs(samples["observables"]["pressure"]["mean"])
    worst = []
    for name, a in samples["observables"].items():
        b = frames["observables"][name]
        for q in ("mean", "error"):
            if abs(a[q] - b[q]) > 1e-12 * max(abs(a[q]), abs(b[q])) + floor:
                worst.append(f"{name} {q}: {a[q]!r} against {b[q]!r}")
        if a["blocks"] != b["blocks"]:
            worst.append(f"{name} blocks: {a['blocks']} against {b['blocks']}")
    check(not worst, f"the {len(samples['observables'])} observables from the frames equal the in-run "
          f"samples' to round-off {worst[:3]}")
    sample14 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "run-schema-1.4.h5")
    r = run([stats, sample14, "--from-frames"])
    check(r.returncode == 1 and "schema 1.4" in r.stderr and "no pairs" in r.stderr,
          f"a 1.4 file is refused for --from-frames: {r.stderr.strip()}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
