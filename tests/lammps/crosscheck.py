#!/usr/bin/env python3
"""Cross-check dem-sim against stock LAMMPS (Debian `lammps`) for the dry model (a = 0).

One configuration with velocities and spins is written as a LAMMPS data file; both codes run it
from that file, with and without shear, and must agree:
  step 0  : forces and torques (and the virial shear stress) to round-off,
  step K  : positions, velocities, spins, forces and torques after K steps to near round-off.
LAMMPS's tilt is set one step ahead (in.crosscheck) so that both codes use the Lees-Edwards offset
of t_n in the force at step n.

Usage: crosscheck.py BUILD_DIR [--workdir DIR]
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
from checklist import setup  # noqa: E402


def run(check, cmd, **kw):
    """The command's output; the test ends (a failed check) when the command fails."""
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    check.require(res.returncode == 0, f"{os.path.basename(cmd[0])} {' '.join(cmd[1:])}",
                  f"{res.stdout[-2000:]}\n{res.stderr[-2000:]}")
    return res.stdout


def read_dump(path):
    """Frames of a LAMMPS custom dump: {step: (box, columns)}."""
    frames = {}
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP"
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        box = [list(map(float, lines[k + 5 + d].split())) for d in range(3)]
        names = lines[k + 8].split()[2:]
        data = np.array([list(map(float, l.split())) for l in lines[k + 9:k + 9 + n]])
        frames[step] = (box, {name: data[:, c] for c, name in enumerate(names)})
        k += 9 + n
    return frames


def read_data(path):
    """(header lines up to Atoms, atom rows, velocity rows, Lx, Ly, tilt) of a dem-export data file."""
    with open(path) as f:
        lines = f.read().splitlines()
    a = lines.index("Atoms # sphere")
    v = lines.index("Velocities")
    atoms = [l.split() for l in lines[a + 1:v] if l.strip()]
    vels = [l.split() for l in lines[v + 1:] if l.strip()]
    def bounds(key):
        w = next(l.split() for l in lines if l.endswith(key))
        return float(w[0]), float(w[1])
    xlo, xhi = bounds("xlo xhi")
    ylo, yhi = bounds("ylo yhi")
    tilt = bounds("xy xz yz")[0]
    return lines[:a], atoms, vels, xhi - xlo, yhi - ylo, tilt


def write_data(path, header, atoms, vels, tilt):
    with open(path, "w") as f:
        for l in header:
            if l.endswith(" atoms"):
                l = f"{len(atoms)} atoms"
            if l.endswith("xy xz yz"):
                l = f"{tilt!r} 0 0 xy xz yz"
            f.write(l + "\n")
        f.write("Atoms # sphere\n\n")
        f.writelines(" ".join(r) + "\n" for r in atoms)
        f.write("\nVelocities\n\n")
        f.writelines(" ".join(r) + "\n" for r in vels)


def cross_boundary_pairs(x, y, radius, lx, ly, tilt, margin):
    """Index pairs that interact through the y boundary (within radsum + margin)."""
    pairs = []
    for i in range(len(x)):
        dy = y[i] - y
        k = np.where(dy > 0.5 * ly, 1, np.where(dy < -0.5 * ly, -1, 0))
        dx = x[i] - x - k * tilt
        dx -= lx * np.round(dx / lx)
        dy = dy - k * ly
        close = (np.hypot(dx, dy) < radius[i] + radius + margin) & (k != 0)
        pairs += [(i, j) for j in np.nonzero(close)[0] if j > i]
    return pairs


def read_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def lammps_virial(log_text):
    """step -> (sigma_xy virial, pressure virial) from the thermo table."""
    rows = {}
    lines = log_text.splitlines()
    for k, line in enumerate(lines):
        if line.split()[:2] == ["Step", "v_sxy_virial"]:
            for row in lines[k + 1:]:
                w = row.split()
                if not w or not w[0].isdigit():
                    break
                rows[int(w[0])] = (float(w[1]), float(w[2]))
    return rows


def rel(diff, reference):
    """Largest |difference| relative to the largest |reference value|."""
    return float(np.max(np.abs(diff)) / max(np.max(np.abs(reference)), 1e-300))


def main():
    t = setup(__doc__, "LAMMPS cross-check",
              lambda ap: ap.add_argument("--steps", type=int, default=1000, help="steps of each run"))
    args, sim, export, check = t.args, t.sim, t.export, t.check
    lmp = shutil.which("lmp")
    check.require(lmp is not None, "stock LAMMPS (`lmp`, Debian package lammps) is installed")

    # A sheared, flowing state: velocities, spins and contacts everywhere.
    run(check, [sim, "--N", "256", "--phi", "0.80", "--shear-rate", "1e-2", "--steps", "2000",
         "--relax-ke", "1e-6", "--out", "prep.h5", "-q"])
    run(check, [export, "prep.h5", "--format", "lammps-data", "--out", "flowing.data"])
    header, atoms, vels, lx, ly, start_tilt = read_data("flowing.data")
    # No pair may interact across the y boundary at step 0: LAMMPS's set-up force already sees the
    # tilt it is given, which is one step ahead (see in.crosscheck). Later contacts across the
    # boundary, formed as the layers slide, are compared exactly.
    x = np.array([float(r[4]) for r in atoms])
    y = np.array([float(r[5]) for r in atoms])
    radius = np.array([0.5 * float(r[2]) for r in atoms])
    drop = {j for _, j in cross_boundary_pairs(x, y, radius, lx, ly, start_tilt, 0.01)}
    atoms = [r for k, r in enumerate(atoms) if k not in drop]
    vels = [r for k, r in enumerate(vels) if k not in drop]
    print(f"{len(drop)} disks removed so that no pair touches across the y boundary at step 0")
    write_data("start.data", header, atoms, vels, start_tilt)

    K = args.steps
    for rate in ("0", "1e-1"):
        tag = "rate" + rate
        write_data(tag + "-lammps.data", header, atoms, vels, start_tilt + float(rate) * ly * 0.0025)
        log = run(check, [lmp, "-in", os.path.join(HERE, "in.crosscheck"), "-var", "data", tag + "-lammps.data",
                   "-var", "rate", rate, "-var", "steps", str(K), "-var", "every", str(K),
                   "-var", "dump", tag + ".dump", "-log", "none"])
        dump = read_dump(tag + ".dump")
        virial = lammps_virial(log)
        run(check, [sim, "--from-lammps", "start.data", "--shear-rate", rate, "--steps", str(K),
             "--frame-interval", str(K), "--sample-interval", str(K), "--out", tag + ".h5", "-q"])
        with h5py.File(tag + ".h5", "r") as f:
            obs = f["observables"]
            ours_sxy = obs["shear_stress"]["value"][:] - obs["shear_stress_kinetic"]["value"][:]
            ours_p = obs["pressure"]["value"][:] - obs["pressure_kinetic"]["value"][:]
            steps = obs["shear_stress"]["step"][:]
        for frame_index, step in ((0, 0), (1, K)):
            run(check, [export, tag + ".h5", "--frame", str(frame_index), "--out", f"{tag}-{step}.csv"])
            ours = read_csv(f"{tag}-{step}.csv")
            box, theirs = dump[step]
            assert np.array_equal(ours["id"], theirs["id"])
            # Triclinic dump bounds are the bounding box: xlo_bound = xlo + min(0, xy), etc.
            tilt = box[0][2]
            lx = (box[0][1] - max(0.0, tilt)) - (box[0][0] - min(0.0, tilt))
            ly = box[1][1] - box[1][0]
            # LAMMPS keeps atoms in the tilted cell and wraps only on reneighbouring steps; compare
            # positions through the Lees-Edwards minimum image with the tilt of that step.
            offset = float(rate) * ly * step * 0.0025 + start_tilt
            dy = ours["y"] - theirs["y"]
            k = np.round(dy / ly)
            dy -= k * ly
            dx = ours["x"] - theirs["x"] - k * offset
            dx -= lx * np.round(dx / lx)
            dvx = ours["vx"] - theirs["vx"] - k * float(rate) * ly
            checks = {
                "position": (float(np.max(np.hypot(dx, dy))), 1e-11),
                "velocity": (rel(np.hypot(dvx, ours["vy"] - theirs["vy"]), np.hypot(theirs["vx"], theirs["vy"])), 1e-11),
                "omega": (rel(ours["omega"] - theirs["omegaz"], theirs["omegaz"]), 1e-11),
                "force": (rel(np.hypot(ours["fx"] - theirs["fx"], ours["fy"] - theirs["fy"]), np.hypot(theirs["fx"], theirs["fy"])), 1e-11),
                "torque": (rel(ours["torque"] - theirs["tqz"], theirs["tqz"]), 1e-11),
            }
            s_index = int(np.where(steps == step)[0][0])
            lmp_sxy, lmp_p = virial[step]
            checks["virial shear stress"] = (abs(ours_sxy[s_index] - lmp_sxy) / abs(lmp_p), 1e-12)
            checks["virial pressure"] = (abs(ours_p[s_index] - lmp_p) / abs(lmp_p), 1e-12)
            if step == K and rate != "0":
                touching = cross_boundary_pairs(ours["x"], ours["y"], 0.5 * ours["diameter"], lx, ly,
                                                offset % lx, 0.0)
                check(touching, f"rate={rate:>5} step={step:4d} {len(touching)} contacts across the y boundary "
                                "(none: Lees-Edwards untested)")
            for name, (err, tol) in checks.items():
                check(err <= tol, f"rate={rate:>5} step={step:4d} {name:20s} max error {err:.3e} (tolerance {tol:.0e})")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
