#!/usr/bin/env python3
"""Ecosystem readers open a dem2d run file: h5py, and MDAnalysis's H5MD reader (Debian
python3-mdanalysis). MDAnalysis needs convert_units=False: dem2d's reduced units (d0, m0, kn)
have no SI equivalent, so the file carries no `unit` attributes.

Usage: check_mdanalysis.py BUILD_DIR [--workdir DIR]
"""
import math
import os
import sys
import warnings

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402


def main():
    t = setup(__doc__, "interoperability (h5py, MDAnalysis)")
    sim, check = t.sim, t.check
    r = run([sim, "--N", "64", "--phi", "0.8", "--relax-ke", "1e-4", "--shear-rate", "5e-2",
             "--steps", "400", "--frame-interval", "100", "--out", "run.h5", "-q"])
    check.require(r.returncode == 0, "dem-sim writes the run file", r.stderr)

    with h5py.File("run.h5", "r") as f:
        pos = f["particles/all/position/value"][:]
        vel = f["particles/all/velocity/value"][:]
        edges = f["particles/all/box/edges/value"][:]
        check(pos.shape == (5, 64, 3), f"h5py reads 5 frames of 64 positions ({pos.shape})")

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
        from MDAnalysis.coordinates.H5MD import H5MDReader
        reader = H5MDReader("run.h5", convert_units=False)
        check(reader.n_frames == 5 and reader.n_atoms == 64,
              f"MDAnalysis sees {reader.n_frames} frames of {reader.n_atoms} atoms")
        u = mda.Universe.empty(64, trajectory=False)
        u.load_new("run.h5", format="H5MD", convert_units=False)
        for ts in u.trajectory:
            k = ts.frame
            check(np.allclose(ts.positions, pos[k], rtol=0, atol=1e-5) and ts.has_velocities and
                  np.allclose(ts.velocities, vel[k], rtol=0, atol=1e-5),
                  f"frame {k}: MDAnalysis positions and velocities equal the stored ones (float32)")
            lx, ly, offset = edges[k][0][0], edges[k][1][1], edges[k][1][0]
            gamma = math.degrees(math.atan2(ly, offset))
            check(abs(ts.dimensions[0] - lx) < 1e-4 and abs(ts.dimensions[5] - gamma) < 1e-3,
                  f"frame {k}: the sheared cell reads as a triclinic box (gamma {ts.dimensions[5]:.4f} deg)")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
