#!/usr/bin/env python3
"""Many runs as a user drives them: dem-collect, the figure scripts and the LAMMPS dump export.

* dem-collect on three short runs (three rates and attractions) writes one row per run, sorted by
  (phi, attraction, shear-rate), whose every shared column (key, window, samples, each
  observable's mean, error and blocks) is, as text, the one dem-stats --csv prints for that file;
  the same runs in another order give the same bytes, and --out again finds it up to date.
* A run short of its window's end is refused with one line naming it; --mark-incomplete keeps it
  with complete = 0 (and dem-stats's numbers). Two files with one key are refused naming both
  (--allow-duplicates keeps both rows); runs of another model (mu) are refused naming the key.
* Every figure script (scripts/figures/) runs headless on the table (distributions.py on dem-dist,
  profiles.py on dem-profile
  JSON) and writes a valid PNG (signature, IHDR size) and PDF (%PDF- ... %%EOF); an existing
  output is refused and kept, --force replaces it; an empty table, a missing column, a curve
  through two N (without --allow-mixed-N) and a bad JSON are one line and exit 1. A log axis whose
  data span less than a decade gets at least two tick labels, none overlapping.
* dem-export --format lammps-dump reads back, with a parser written here, to the stored values bit
  for bit (ids, types, radii, positions, velocities, spins, forces, torques, pressures), with the
  box by LAMMPS's bounding-box convention (xlo = xlo_bound - min(0, xy), ...) and the tilt equal
  to the frame's offset up to a whole Lx, inside [-Lx/2, Lx/2); MDAnalysis's LAMMPSDUMP reader
  (when installed) sees the frames, steps, positions and sheared cell; --frames A:B gives frames
  A to B-1; bad ranges are refused.

Usage: check_collect.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import csv
import io
import os
import shutil
import struct
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import digest, run, setup  # noqa: E402

PYTHON = "/usr/bin/python3"
BASE = {"N": "128", "phi": "0.8", "strain": "0.4", "window-start": "0.2", "window-end": "0.4",
        "sample-interval": "20", "threads": "1"}
RUNS = {  # name: its keys beyond BASE
    "r1.h5": {"shear-rate": "1e-2", "attraction": "0"},
    "r2.h5": {"shear-rate": "3e-2", "attraction": "1e-3"},
    "r3.h5": {"shear-rate": "3e-3", "attraction": "1e-4"},
    "short.h5": {"shear-rate": "1e-2", "attraction": "1e-4", "strain": "0.3"},  # short of 0.4
    "mu.h5": {"shear-rate": "3e-2", "attraction": "0", "mu": "0.5"},  # another model
    # For the dump: frames past strain 0.5, whose offsets (above Lx/2) become negative tilts.
    "dump.h5": {"shear-rate": "5e-2", "attraction": "1e-3", "N": "64", "strain": "0.8",
                "window-end": "0.8", "frame-strain": "0.1"},
}
FIGURES = ("flow_curves", "stress_budget", "rate_response", "state_map")


def sim_command(sim, name):
    keys = dict(BASE, **RUNS[name])
    return [sim, "-q", "--out", name] + [x for k, v in keys.items() for x in ("--" + k, v)]


def csv_rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def one_line(r):
    return len(r.stderr.strip().splitlines()) == 1


def valid_png(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return False
    width, height = struct.unpack(">II", head[16:24])
    return width > 100 and height > 100


def valid_pdf(path):
    with open(path, "rb") as f:
        data = f.read()
    return data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF") and len(data) > 1000


def read_dump(path):
    """A LAMMPS text dump by the format's definition: blocks of ITEM: lines, the box bounds by the
    triclinic bounding-box convention, the atoms by the columns their header names."""
    frames = []
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines) and lines[k].strip():
        assert lines[k] == "ITEM: TIMESTEP", lines[k]
        step = int(lines[k + 1])
        assert lines[k + 2] == "ITEM: NUMBER OF ATOMS"
        n = int(lines[k + 3])
        assert lines[k + 4] == "ITEM: BOX BOUNDS xy xz yz pp pp pp", lines[k + 4]
        xlo_b, xhi_b, xy = map(float, lines[k + 5].split())
        ylo_b, yhi_b, xz = map(float, lines[k + 6].split())
        zlo, zhi, yz = map(float, lines[k + 7].split())
        box = {"xlo": xlo_b - min(0.0, xy, xz, xy + xz), "xhi": xhi_b - max(0.0, xy, xz, xy + xz),
               "ylo": ylo_b - min(0.0, yz), "yhi": yhi_b - max(0.0, yz), "xy": xy, "xz": xz,
               "yz": yz, "zlo": zlo, "zhi": zhi}
        assert lines[k + 8].startswith("ITEM: ATOMS ")
        columns = lines[k + 8].split()[2:]
        rows = [lines[k + 9 + i].split() for i in range(n)]
        assert all(len(r) == len(columns) for r in rows)
        atoms = {c: np.array([float(r[j]) for r in rows]) for j, c in enumerate(columns)}
        frames.append({"step": step, "n": n, "box": box, "columns": columns, "atoms": atoms})
        k += 9 + n
    return frames


def tick_labels(ax, renderer):
    """The drawn x tick labels of `ax` (major and minor, inside the view) and whether any two of
    them overlap."""
    lo, hi = ax.get_xlim()
    ticks = [(t.label1, v) for t, v in zip(ax.xaxis.get_major_ticks() + ax.xaxis.get_minor_ticks(),
                                           list(ax.xaxis.get_majorticklocs()) + list(ax.xaxis.get_minorticklocs()))]
    boxes = [(lab.get_text(), lab.get_window_extent(renderer)) for lab, v in ticks
             if lab.get_visible() and lab.get_text() and lo <= v <= hi]
    overlap = any(a.overlaps(b) for i, (_, a) in enumerate(boxes) for _, b in boxes[i + 1:])
    return [text for text, _ in boxes], overlap


def check_tick_labels(check, figures):
    """figtable.log_axes on a flow-curve panel whose rates span less than a decade (1e-3 to 5e-3):
    at least two rate labels and none overlapping (matplotlib 3.6's own log axis labels 2, 3 and
    4 x 10^-3 into each other: reported beside, not required)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sys.path.insert(0, figures)
    import figtable
    result = {}
    for label, ours in (("matplotlib", False), ("log_axes", True)):
        fig, ax = plt.subplots(figsize=(3.2, 2.6))
        ax.plot([1e-3, 2e-3, 5e-3], [2.1e-3, 3.0e-3, 5.2e-3], "o-")
        if ours:
            figtable.log_axes(ax, "xy")
        else:
            ax.set_xscale("log")
            ax.set_yscale("log")
        fig.tight_layout()
        fig.canvas.draw()
        result[label] = tick_labels(ax, fig.canvas.get_renderer())
        plt.close(fig)
    texts, overlap = result["log_axes"]
    check(len(texts) >= 2 and not overlap,
          f"rates 1e-3 to 5e-3: the rate labels {texts} do not overlap (matplotlib's own "
          f"{result['matplotlib'][0]} do: {result['matplotlib'][1]})")


def main():
    t = setup(__doc__, "dem-collect", source=True)
    check, tools = t.check, os.path.join(t.build, "tools")
    stats, collect = os.path.join(tools, "dem-stats"), os.path.join(tools, "dem-collect")
    dist, figures = os.path.join(tools, "dem-dist"), os.path.join(t.source, "scripts", "figures")

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(zip(RUNS, pool.map(lambda n: run(sim_command(t.sim, n)), RUNS)))
    bad = {n: r.stderr for n, r in results.items() if r.returncode != 0}
    check.require(not bad, f"{len(RUNS)} short sheared runs", str(bad))
    three = ["r1.h5", "r2.h5", "r3.h5"]

    # dem-collect against dem-stats, column by column, as text.
    r = run([collect] + three + ["--out", "table.csv"])
    check.require(r.returncode == 0 and os.path.exists("table.csv"), "dem-collect r1 r2 r3 --out",
                  r.stderr)
    table = csv_rows(open("table.csv").read())
    check([row["file"] for row in table] == ["r1.h5", "r3.h5", "r2.h5"],
          f"one row per run, sorted by attraction then rate ({[row['file'] for row in table]})")
    header = open("table.csv").readline().strip().split(",")
    check(header[:9] == ["phi", "attraction", "shear-rate", "N", "file", "window_start",
                         "window_end", "samples", "complete"]
          and all(row["complete"] == "1" for row in table),
          "the key, file, window, samples and complete columns come first; every run complete")
    differ, compared = [], 0
    for row in table:
        ref = csv_rows(run([stats, row["file"], "--csv"]).stdout)[0]
        for col, value in row.items():
            if col == "complete":
                continue
            compared += 1
            if ref.get(col) != value:
                differ.append(f"{row['file']} {col}: {value} against dem-stats {ref.get(col)}")
    stats_header = run([stats, "r1.h5", "--csv"]).stdout.splitlines()[0].split(",")
    observables = [c[:-len("_error")] for c in stats_header if c.endswith("_error")]
    check(header[9:] == [c for o in observables for c in (o, o + "_error", o + "_blocks")]
          and len(observables) >= 21,
          f"then each of dem-stats's {len(observables)} observables: mean, error, blocks")
    check(compared == 3 * (len(header) - 1) and not differ,
          f"every one of the {compared} cells equals dem-stats --csv's text {differ[:3]}")
    r = run([collect, "r3.h5", "r2.h5", "r1.h5"])
    check(r.returncode == 0 and r.stdout == open("table.csv").read(),
          "the same runs in another order give the same bytes")
    r = run([collect] + three + ["--out", "table.csv"])
    check(r.returncode == 0 and "up to date" in r.stderr, f"--out again: {r.stderr.strip()}")

    # Incomplete runs, duplicates, another model.
    r = run([collect, "r1.h5", "short.h5"])
    check(r.returncode == 1 and one_line(r) and "short.h5" in r.stderr
          and "has not reached its window's end" in r.stderr and "0.3" in r.stderr and not r.stdout,
          f"a run short of its window's end is refused by name: {r.stderr.strip()}")
    r = run([collect, "r1.h5", "short.h5", "--mark-incomplete"])
    rows = {row["file"]: row for row in csv_rows(r.stdout)}
    ref = csv_rows(run([stats, "short.h5", "--csv"]).stdout)[0]
    check(r.returncode == 0 and rows.get("short.h5", {}).get("complete") == "0"
          and rows["r1.h5"]["complete"] == "1"
          and rows["short.h5"]["shear_stress"] == ref["shear_stress"]
          and rows["short.h5"]["samples"] == ref["samples"],
          "--mark-incomplete keeps it with complete = 0 and dem-stats's numbers")
    shutil.copy("r1.h5", "copy.h5")
    r = run([collect, "r1.h5", "copy.h5", "r2.h5"])
    check(r.returncode == 1 and one_line(r) and "copy.h5 and r1.h5" in r.stderr
          and "same run key" in r.stderr, f"two runs with one key are refused: {r.stderr.strip()}")
    r = run([collect, "r1.h5", "copy.h5", "--allow-duplicates"])
    check(r.returncode == 0 and [row["file"] for row in csv_rows(r.stdout)] == ["copy.h5", "r1.h5"],
          "--allow-duplicates keeps both rows")
    r = run([collect, "r1.h5", "mu.h5"])
    check(r.returncode == 1 and one_line(r) and "differ in mu" in r.stderr,
          f"runs of another model are refused: {r.stderr.strip()}")
    r = run([collect])
    check(r.returncode == 2 and "no run file" in r.stderr, "no file is bad usage")

    check_tick_labels(check, figures)

    # The figure scripts, headless, on the table.
    env = dict(os.environ, MPLBACKEND="", DISPLAY="")
    for name in FIGURES:
        script = os.path.join(figures, name + ".py")
        r = run([PYTHON, script, "table.csv", "--out", name], env=env)
        ok = r.returncode == 0 and valid_png(name + ".png") and valid_pdf(name + ".pdf")
        check(ok, f"{name}.py writes a valid {name}.png and {name}.pdf {r.stderr.strip()[-300:]}")
        if not ok:
            continue
        before = digest(name + ".png")
        r = run([PYTHON, script, "table.csv", "--out", name], env=env)
        check(r.returncode == 1 and one_line(r) and "exists" in r.stderr
              and digest(name + ".png") == before,
              f"{name}.py refuses to overwrite its output: {r.stderr.strip()}")
        r = run([PYTHON, script, "table.csv", "--out", name, "--force"], env=env)
        check(r.returncode == 0 and valid_png(name + ".png"), f"{name}.py --force replaces it")
    r = run([dist, "r1.h5", "r2.h5", "--out", "dist.json"])
    check.require(r.returncode == 0, "dem-dist r1 r2 --out dist.json", r.stderr)
    r = run([PYTHON, os.path.join(figures, "distributions.py"), "dist.json", "--label", "dry",
             "--label", "cohesive", "--out", "distributions"], env=env)
    check(r.returncode == 0 and valid_png("distributions.png") and valid_pdf("distributions.pdf"),
          f"distributions.py writes a valid PNG and PDF {r.stderr.strip()[-300:]}")
    profile = os.path.join(os.path.dirname(dist), "dem-profile")
    r = run([profile, "r1.h5", "r2.h5", "--out", "profile.json"])
    check.require(r.returncode == 0, "dem-profile r1 r2 --out profile.json", r.stderr)
    r = run([PYTHON, os.path.join(figures, "profiles.py"), "profile.json", "--label", "dry",
             "--label", "cohesive", "--out", "profiles"], env=env)
    check(r.returncode == 0 and valid_png("profiles.png") and valid_pdf("profiles.pdf"),
          f"profiles.py writes a valid PNG and PDF {r.stderr.strip()[-300:]}")
    r = run([PYTHON, os.path.join(figures, "profiles.py"), "dist.json", "--out", "p2"], env=env)
    check(r.returncode == 1 and one_line(r) and "not a dem-profile output" in r.stderr
          and not os.path.exists("p2.png"), f"profiles.py on dem-dist's JSON: {r.stderr.strip()}")

    # Bad input to the figure scripts.
    flow = os.path.join(figures, "flow_curves.py")
    open("empty.csv", "w").close()
    r = run([PYTHON, flow, "empty.csv", "--out", "e"])
    check(r.returncode == 1 and one_line(r) and "empty.csv" in r.stderr
          and not os.path.exists("e.png"), f"an empty table: {r.stderr.strip()}")
    lines = open("table.csv").read().splitlines()
    cols = lines[0].split(",")
    drop = cols.index("shear_stress_error")
    with open("nocol.csv", "w") as f:
        for line in lines:
            cells = line.split(",")
            f.write(",".join(cells[:drop] + cells[drop + 1:]) + "\n")
    r = run([PYTHON, flow, "nocol.csv", "--out", "e"])
    check(r.returncode == 1 and one_line(r) and "shear_stress_error" in r.stderr,
          f"a missing column is named: {r.stderr.strip()}")
    r = run([PYTHON, flow, "nope.csv", "--out", "e"])
    check(r.returncode == 1 and one_line(r) and "nope.csv" in r.stderr, "a missing table is named")
    # Two runs of one curve (phi 0.8, a 0) with N 128 and 64.
    with open("mixed.csv", "w") as f:
        f.write(lines[0] + "\n" + lines[1] + "\n")
        cells = lines[1].split(",")
        cells[cols.index("N")], cells[cols.index("shear-rate")] = "64", "0.1"
        f.write(",".join(cells) + "\n")
    for name in FIGURES:
        r = run([PYTHON, os.path.join(figures, name + ".py"), "mixed.csv", "--out", "m" + name])
        check(r.returncode == 1 and one_line(r) and "mixes N = 64, 128" in r.stderr,
              f"{name}.py refuses a curve through two N: {r.stderr.strip()}")
    r = run([PYTHON, flow, "mixed.csv", "--out", "mixed", "--allow-mixed-N"])
    check(r.returncode == 0 and valid_png("mixed.png"), "--allow-mixed-N draws it")
    open("bad.json", "w").write("{not json")
    r = run([PYTHON, os.path.join(figures, "distributions.py"), "bad.json", "--out", "b"])
    check(r.returncode == 1 and one_line(r) and "bad.json" in r.stderr,
          f"a bad JSON is one line: {r.stderr.strip()}")

    # The LAMMPS dump: read back with a parser of the format's own definition.
    r = run([t.export, "dump.h5", "--format", "lammps-dump", "--out", "dump.lammpstrj"])
    check.require(r.returncode == 0, "dem-export --format lammps-dump --out dump.lammpstrj", r.stderr)
    dump = read_dump("dump.lammpstrj")
    with h5py.File("dump.h5", "r") as f:
        a = f["particles/all"]
        steps = a["position/step"][()]
        order = np.argsort(a["id"][()])
        fields = {"id": a["id"][()][order], "type": a["species"][()][order],
                  "radius": 0.5 * a["diameter"][()][order]}
        per_frame = {"x": ("position/value", 0), "y": ("position/value", 1),
                     "z": ("position/value", 2), "vx": ("velocity/value", 0),
                     "vy": ("velocity/value", 1), "omegaz": ("omega/value", None),
                     "fx": ("force/value", 0), "fy": ("force/value", 1),
                     "tqz": ("torque/value", None), "pressure": ("pressure/value", None)}
        stored = {c: a[path][()] for c, (path, _) in per_frame.items()}
        offsets = a["box/lees_edwards/offset/value"][()]
        edges = a["box/edges/value"][()]
        origin = (a["box"].attrs["origin_x"], a["box"].attrs["origin_y"])
    check(len(dump) == len(steps) >= 3 and [d["step"] for d in dump] == list(steps),
          f"one block per frame ({len(dump)} of {len(steps)}), with the frame's step")
    check(all(d["columns"] == ["id", "type", "radius", "x", "y", "z", "vx", "vy", "omegaz", "fx",
                               "fy", "tqz", "pressure"] for d in dump), "the documented columns")
    mismatch = []
    for k, d in enumerate(dump):
        for c, v in fields.items():
            if not np.array_equal(d["atoms"][c], v):
                mismatch.append(f"frame {k} {c}")
        for c, (path, axis) in per_frame.items():
            want = stored[c][k][order] if axis is None else stored[c][k][order, axis]
            if not np.array_equal(d["atoms"][c], want):
                mismatch.append(f"frame {k} {c}")
    check(not mismatch, f"every value of every frame reads back bit for bit {mismatch[:4]}")
    box_bad, tilts = [], []
    for k, d in enumerate(dump):
        b, lx, ly = d["box"], edges[k][0][0], edges[k][1][1]
        turns = (offsets[k] - b["xy"]) / lx
        tilts.append(b["xy"])
        if not (b["xlo"] == origin[0] and b["ylo"] == origin[1] and b["yhi"] - b["ylo"] == ly
                and abs((b["xhi"] - b["xlo"]) - lx) <= 1e-14 * lx
                and turns in (0.0, 1.0) and -lx / 2 <= b["xy"] < lx / 2
                and b["xz"] == 0 and b["yz"] == 0 and b["zlo"] == -0.5 and b["zhi"] == 0.5):
            box_bad.append((k, b, lx, ly, offsets[k]))
    check(not box_bad and min(tilts) < 0 < max(tilts),
          f"the box and its tilt: xy = the offset up to a whole Lx, in [-Lx/2, Lx/2) {box_bad[:1]}")

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import MDAnalysis as mda
    except ImportError:
        mda = None
        print("note: MDAnalysis not installed; its LAMMPSDUMP reader is not checked")
    if mda is not None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            u = mda.Universe("dump.lammpstrj", format="LAMMPSDUMP")
            seen = []
            for ts in u.trajectory:
                k = ts.frame
                # The whole (N, 3) position rows; MDAnalysis moves the box's lower corner
                # (xlo, ylo, zlo) to the origin.
                pos = stored["x"][k][order] - np.array([origin[0], origin[1], -0.5])
                cell = ts.triclinic_dimensions
                lx, ly = edges[k][0][0], edges[k][1][1]
                seen.append(ts.data["step"] == steps[k]
                            and np.allclose(ts.positions, pos, rtol=1e-6, atol=1e-5)
                            and abs(cell[0][0] - lx) < 1e-5 * lx and abs(cell[1][1] - ly) < 1e-5 * ly
                            and abs(cell[1][0] - tilts[k]) < 1e-5 * lx)
        check(u.trajectory.n_frames == len(steps) and u.atoms.n_atoms == 64 and all(seen),
              f"MDAnalysis's LAMMPSDUMP reader: {u.trajectory.n_frames} frames, their steps, "
              f"positions (float32) and the sheared cell")

    r = run([t.export, "dump.h5", "--format", "lammps-dump", "--frames", "1:3"])
    part = open("dump.lammpstrj").read().split("ITEM: TIMESTEP\n")[1:]
    check(r.returncode == 0 and r.stdout == "ITEM: TIMESTEP\n" + "ITEM: TIMESTEP\n".join(part[1:3]),
          "--frames 1:3 writes frames 1 and 2, as in the full dump")
    r = run([t.export, "dump.h5", "--format", "lammps-dump", "--frames", f"2:{len(steps) + 1}"])
    check(r.returncode == 1 and one_line(r) and f"holds {len(steps)} frames" in r.stderr
          and not r.stdout, f"a range past the last frame is refused: {r.stderr.strip()}")
    for bad in ("3:3", "x:2", "2"):
        r = run([t.export, "dump.h5", "--format", "lammps-dump", "--frames", bad])
        check(r.returncode == 2 and one_line(r), f"--frames {bad} is bad usage: {r.stderr.strip()}")
    r = run([t.export, "r2.h5", "--format", "csv", "--frames", "0:1"])
    check(r.returncode == 2 and "lammps-dump" in r.stderr, "--frames belongs to lammps-dump")
    before = digest("dump.lammpstrj")
    r = run([t.export, "dump.h5", "--format", "lammps-dump", "--out", "dump.lammpstrj"])
    check(r.returncode == 1 and digest("dump.lammpstrj") == before and not os.path.exists("dump.lammpstrj.partial"),
          "an existing dump is never overwritten")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
