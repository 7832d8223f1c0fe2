#!/usr/bin/env python3
"""End-to-end checks of dem-sim and dem-export as a user drives them.

Bad input gets a one-line error naming the culprit and a non-zero exit; an existing output is never
overwritten; repeating a finished command does no work; --steps 0 stores the initial frame with its
forces and pressures; dem-export prints the documented CSV columns in full precision and writes
LAMMPS data files that dem-sim reads back to the same state.

Usage: check_cli.py BUILD_DIR [--workdir DIR]
"""
import os
import shutil
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import digest, run, setup  # noqa: E402


def main():
    t = setup(__doc__, "CLI checks")
    build, sim, export, check = t.build, t.sim, t.export, t.check

    small = ["--N", "64", "--phi", "0.8", "--relax-ke", "1e-5", "-q"]

    # Every key with its default as written and its unit: tests/cli/check_parameters.py.
    h = run([sim, "--help"])
    check(h.returncode == 0 and h.stdout.startswith("dem-sim [SCENE]"), "dem-sim --help prints the synopsis")
    for tool in (sim, export, t.log):
        v = run([tool, "--version"])
        check(v.returncode == 0 and v.stdout.startswith(os.path.basename(tool) + " (dem2d) "),
              f"{os.path.basename(tool)} --version")
        u = run([tool, "--no-such-option"])
        lines = [l for l in u.stderr.splitlines() if l.strip()]
        check(u.returncode == 2 and len(lines) == 1 and lines[0].startswith(os.path.basename(tool) + ": error: "),
              f"{os.path.basename(tool)}: an unknown option is bad usage, exit 2, one line: {lines[:1]}")

    # Bad input: one line on stderr naming the culprit, non-zero exit, no output file.
    bad = {
        "unknown key": (["--frobnicate", "1"], "frobnicate"),
        "phi above 1": (["--phi", "1.2"], "phi"),
        "phi zero": (["--phi", "0"], "phi"),
        "negative attraction": (["--attraction", "-1e-3"], "attraction"),
        "dt zero": (["--dt", "0"], "dt"),
        "N below 2": (["--N", "1"], "N"),
        "non-numeric value": (["--phi", "abc"], "phi"),
        "missing data file": (["--from-lammps", "nope.data"], "nope.data"),
        "friction without spring": (["--kt", "0"], "kt"),
    }
    for name, (extra, culprit) in bad.items():
        out = f"bad-{name.replace(' ', '-')}.h5"
        base = [] if "--N" in extra else ["--N", "64"]
        r = run([sim, "--steps", "1", "--out", out, "-q"] + base + extra)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        check(r.returncode != 0 and len(lines) == 1 and culprit in lines[0] and not os.path.exists(out),
              f"bad input ({name}) -> one-line error naming '{culprit}': {lines[:1]}")

    with open("unknown-key.cfg", "w") as f:
        f.write("N = 64\nwobble = 3\n")
    r = run([sim, "unknown-key.cfg", "--out", "x.h5", "-q"])
    check(r.returncode != 0 and "unknown-key.cfg" in r.stderr and "wobble" in r.stderr,
          "unknown scene-file key names the file and the key")

    malformed = {
        "no atoms count": "title\n\n0 10 xlo xhi\n0 10 ylo yhi\n",
        "short Atoms row": "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # sphere\n\n1 1 1 1 0.5 0.5\n2 1 1 1 3 3 0\n",
        "count mismatch": "title\n\n3 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # sphere\n\n1 1 1 1 0.5 0.5 0\n2 1 1 1 3 3 0\n",
        "not a number": "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # sphere\n\n1 1 1 1 0.5 zz 0\n2 1 1 1 3 3 0\n",
        "wrong atom style": "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # atomic\n\n1 1 0.5 0.5 0\n2 1 3 3 0\n",
    }
    for name, text in malformed.items():
        path = name.replace(" ", "-") + ".data"
        with open(path, "w") as f:
            f.write(text)
        r = run([sim, "--from-lammps", path, "--steps", "1", "--out", path + ".h5", "-q"])
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        check(r.returncode != 0 and len(lines) == 1 and path in lines[0] and not os.path.exists(path + ".h5"),
              f"malformed data file ({name}) -> one-line error naming the file: {lines[:1]}")

    # --steps 0: the initial frame with forces and pressures.
    r = run([sim] + small + ["--attraction", "1e-3", "--steps", "0", "--out", "zero.h5"])
    check(r.returncode == 0, "--steps 0 runs")
    with h5py.File("zero.h5", "r") as f:
        pos = f["particles/all/position/value"]
        check(pos.shape == (1, 64, 3), "--steps 0 stores exactly one frame of 64 particles")
        check(np.any(f["particles/all/force/value"][0] != 0) and np.any(f["particles/all/pressure/value"][0] != 0),
              "the initial frame carries forces and pressures")

    # A run, then the same command again: nothing is overwritten and no work is done.
    cmd = [sim] + small + ["--attraction", "1e-3", "--shear-rate", "1e-2", "--steps", "300",
                           "--sample-interval", "100", "--frame-interval", "200", "--out", "run.h5"]
    r = run(cmd)
    check(r.returncode == 0, "a short sheared cohesive run finishes")
    before = digest("run.h5")
    r2 = run(cmd)
    check(r2.returncode == 0 and "already complete" in r2.stdout and digest("run.h5") == before,
          "repeating a finished command does no work and leaves the file untouched")
    r3 = run([sim] + small + ["--attraction", "2e-3", "--steps", "300", "--out", "run.h5"])
    check(r3.returncode != 0 and "run.h5" in r3.stderr and digest("run.h5") == before,
          "a different run refuses to overwrite an existing file")
    with h5py.File("run.h5", "r") as f:
        steps = list(f["particles/all/position/step"][:])
        check(steps == [0, 200, 300], f"frames at 0, every frame-interval, and the last step: {steps}")
        obs_steps = list(f["observables/shear_stress/step"][:])
        check(obs_steps == [0, 100, 200, 300], f"samples at 0, every sample-interval, and the last step: {obs_steps}")

    # dem-export CSV: columns, one row per particle sorted by id, full precision.
    r = run([export, "run.h5", "--frame", "last", "--format", "csv"])
    lines = r.stdout.splitlines()
    check(r.returncode == 0 and lines[0] == "id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure",
          "dem-export csv header")
    rows = [l.split(",") for l in lines[1:]]
    ids = [int(row[0]) for row in rows]
    check(len(rows) == 64 and ids == sorted(ids), "dem-export csv: one row per particle, sorted by id")
    with h5py.File("run.h5", "r") as f:
        x_stored = f["particles/all/position/value"][-1][:, 0]
    check(np.array_equal(np.array([float(row[3]) for row in rows]), x_stored),
          "dem-export csv round-trips positions bit for bit")
    r = run([export, "run.h5", "--frame", "7"])
    check(r.returncode != 0 and "frame 7" in r.stderr, "dem-export of a missing frame names it")
    r = run([export, "nope.h5"])
    check(r.returncode != 0 and "nope.h5" in r.stderr, "dem-export of a missing file names it")
    with open("garbage.h5", "wb") as f:
        f.write(b"\x89HDF\r\n\x1a\n" + os.urandom(2000))
    r = run([export, "garbage.h5"])
    check(r.returncode != 0 and "garbage.h5" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "dem-export of a corrupt file gives a one-line error")

    # LAMMPS data round trip: export, start from it with --steps 0, export again.
    r = run([export, "run.h5", "--format", "lammps-data", "--out", "state.data"])
    check(r.returncode == 0, "dem-export lammps-data")
    r = run([export, "run.h5", "--format", "lammps-data", "--out", "state.data"])
    check(r.returncode != 0 and "state.data" in r.stderr, "dem-export never overwrites its --out")
    r = run([sim, "--from-lammps", "state.data", "--attraction", "1e-3", "--shear-rate", "1e-2", "--steps", "0",
             "--out", "back.h5", "-q"])
    check(r.returncode == 0, "dem-sim --from-lammps reads the exported data file")
    a = run([export, "run.h5", "--format", "csv"]).stdout.splitlines()
    b = run([export, "back.h5", "--format", "csv"]).stdout.splitlines()
    cols = lambda lines, k: [l.split(",")[k] for l in lines[1:]]
    check(all(cols(a, k) == cols(b, k) for k in range(0, 8)),
          "id, type, diameter, positions, velocities and spins survive the LAMMPS data round trip exactly")
    with h5py.File("run.h5", "r") as f, h5py.File("back.h5", "r") as g:
        m1, m2 = f["particles/all/mass"][:], g["particles/all/mass"][:]
        check(np.max(np.abs(m1 - m2) / m1) < 1e-15, "masses survive the density conversion to round-off")
        off1 = f["particles/all/box/lees_edwards/offset/value"][-1]
        off2 = g["particles/all/box/lees_edwards/offset/value"][0]
        check(abs(off1 - off2) < 1e-12, f"the Lees-Edwards offset survives as the tilt ({off1} vs {off2})")

    # The benchmark's side-by-side mode on a user's own data file: bad input stops it before it runs
    # anything, with the culprit named, and it never overwrites its --out.
    bench = [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench",
                                          "performance", "benchmark.py"), build]
    r = run(bench + ["--reps", "0"])
    check(r.returncode != 0 and "--reps 0" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "benchmark refuses --reps 0 in one line")
    r = run(bench + ["--data", "missing.data"])
    check(r.returncode != 0 and "missing.data" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "benchmark --data names a missing data file in one line")
    with open("notes.txt", "w") as f:
        f.write("not a data file\n")
    r = run(bench + ["--data", "notes.txt"])
    check(r.returncode != 0 and "notes.txt" in r.stderr and "atoms" in r.stderr,
          "benchmark --data refuses a file without an 'N atoms' line")
    r = run(bench + ["--data", "state.data", "--rates", "1e-4,fast"])
    check(r.returncode != 0 and "--rates" in r.stderr, "benchmark --data names malformed --rates")
    before = digest("notes.txt")
    r = run(bench + ["--data", "state.data", "--out", "notes.txt"])
    check(r.returncode != 0 and "notes.txt" in r.stderr and digest("notes.txt") == before,
          "benchmark --data never overwrites its --out")
    r = run(bench + ["--data", "state.data", "--out=notes.txt", "--quick", "--rates", "1e-4"])
    check(r.returncode != 0 and "notes.txt" in r.stderr and digest("notes.txt") == before,
          "benchmark --data never overwrites its --out=PAGE either")

    # A page flags the cases where the VM's vector probe found the two vCPUs sharing one core.
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench",
                                    "performance"))
    import benchmark
    # One-thread rates by CPU (LAMMPS, dem-sim): CPU 1 at 0.8 of CPU 0's speed.
    by_cpu = {0: (1e7, 5e7), 1: (0.8e7, 4e7)}
    rows = [dict(rate=1e-4, a=a, threads=t, lmp_loop=1e7 * t, ours_loop=5e7 * (1.2 if t == 2 else 1.0),
                 lmp_wall=1.0, ours_wall=1.0, machine=1.0, by_cpu=by_cpu if t == 1 else {})
            for a in (0.0, 1e-3) for t in (1, 2)]
    page = benchmark.given_file_page("own.data", 8192, rows, 2000, 5)
    check("shared one core" in page and "1.00 times" in page,
          "a benchmark page flags a case where two threads shared one core's vector units")
    page = benchmark.given_file_page("own.data", 8192, [dict(r, machine=1.95) for r in rows], 2000, 5)
    check("shared one core" not in page, "a benchmark page does not flag two whole cores")
    # Two threads: 6e7 of dem-sim's 5e7 + 4e7 summed, LAMMPS's 2e7 of 1e7 + 0.8e7.
    check("dem-sim 5e+07 / 4e+07" in page and "ratio 5.00 / 5.00" in page and
          "two threads 0.67 of the two CPUs' one-thread rates summed (LAMMPS 1.11)" in page,
          "a benchmark page gives each CPU's one-thread rates and two threads against their sum")
    one_cpu = [dict(r, by_cpu={0: by_cpu[0]} if r["threads"] == 1 else {}) for r in rows]
    check("best on CPU" not in benchmark.given_file_page("own.data", 8192, one_cpu, 2000, 5),
          "a benchmark page on one CPU has no line comparing CPUs")

    # The machine probe: an unknown option is refused in one line that names it (its --memory
    # ladder itself is timing, which the benchmark page reports and no test asserts).
    probe = os.path.join(build, "bench", "dem-bench-machine")
    r = run([probe, "--memroy"])
    check(r.returncode != 0 and "--memroy" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "dem-bench-machine names an unknown option in one line")

    # An impossible list skin in a checkpoint (written as valid HDF5, so no checksum catches it): a
    # restart refuses it in one line naming the file and the checkpoint, and leaves the file as it was.
    shutil.copy("run.h5", "bad-skin.h5")
    with h5py.File("bad-skin.h5", "r+") as f:
        skins = f["checkpoints/list_skin"][:]
        skins[-1] = -0.5
        f["checkpoints/list_skin"][:] = skins
    before = digest("bad-skin.h5")
    r = run([sim, "--restart", "bad-skin.h5", "--steps", "400", "-q"])
    check(r.returncode != 0 and "bad-skin.h5" in r.stderr and "skin" in r.stderr
          and len(r.stderr.strip().splitlines()) == 1 and digest("bad-skin.h5") == before,
          "a restart refuses a checkpoint's impossible list skin in one line, leaving the file")

    # A schema-1.1 file continued by this version keeps its version and layout; --verify then says
    # why its segments agree to round-off only (their checkpoints lack the 1.2 list record).
    sample = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "run-schema-1.1.h5")
    shutil.copy(sample, "schema-1.1.h5")
    r = run([sim, "--restart", "schema-1.1.h5", "--steps", "250", "--checkpoint-interval", "50", "-q"])
    with h5py.File("schema-1.1.h5", "r") as f:
        layout_kept = (list(f["h5md/modules/dem2d"].attrs["version"]) == [1, 1]
                       and "list_sheared_reference_x" not in f["checkpoints"] and len(f["checkpoints/step"]) == 6)
    check(r.returncode == 0 and layout_kept, "a continued schema-1.1 file keeps its version and layout")
    v = run([sim, "--verify", "schema-1.1.h5"])
    differing = [l for l in v.stdout.splitlines() if "DIFFERS" in l]
    check(v.returncode == 4 and differing and all("no complete neighbour-list record" in l for l in differing),
          "--verify of a schema-1.1 file names the missing list record where a segment differs")

    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
