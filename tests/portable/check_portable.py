#!/usr/bin/env python3
"""The portable build (-DDEM_NATIVE=OFF: baseline x86-64, SSE2, no AVX-512) must build without
warnings and give bit for bit the results of the native build: the pair kernel's lanes are plain
IEEE operations however wide the host's vectors are.

Configures and builds dem-sim in WORKDIR/build with DEM_NATIVE=OFF, runs one cohesive, frictional,
sheared scene (preparation included) with both builds (the portable one also on two threads), and
compares every checkpoint state, spring and observable exactly.

Usage: check_portable.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402


def main():
    t = setup(__doc__, "portable build", source=True)
    check = t.check
    portable = os.path.join(t.work, "build")
    configure = subprocess.run(["cmake", "-S", t.source, "-B", portable, "-DCMAKE_BUILD_TYPE=Release",
                                "-DDEM_NATIVE=OFF", "-DDEM_BUILD_TESTS=OFF"], capture_output=True, text=True)
    check.require(configure.returncode == 0, "configure the portable build",
                  configure.stdout[-2000:] + configure.stderr[-2000:])
    build = subprocess.run(["cmake", "--build", portable, "-j2", "--target", "dem-sim"], capture_output=True, text=True)
    out = build.stdout + build.stderr
    check.require(build.returncode == 0, "build the portable dem-sim", out[-3000:])
    warnings = "\n".join(l for l in out.splitlines() if "warning" in l)[:2000]
    check("warning" not in out, "the portable build prints no warnings" + (":\n" + warnings if warnings else ""))
    objdump = subprocess.run(["objdump", "-d", os.path.join(portable, "tools", "dem-sim")], capture_output=True, text=True)
    check(not (objdump.returncode == 0 and "zmm" in objdump.stdout),
          "the portable dem-sim contains no AVX-512 (zmm) instructions")

    scene = ["--N", "256", "--phi", "0.8", "--attraction", "1e-3", "--shear-rate", "1e-2", "--relax-ke", "1e-4",
             "--steps", "400", "--sample-interval", "50", "--frame-interval", "200", "--checkpoint-interval", "100",
             "-q"]
    files = {}
    # The portable build also on two threads: its team steps pack the halo with SSE2 stores.
    runs = (("native", t.build, "1"), ("portable", portable, "1"), ("portable-2-threads", portable, "2"))
    for name, b, threads in runs:
        files[name] = os.path.join(t.work, f"{name}.h5")
        r = subprocess.run([os.path.join(b, "tools", "dem-sim")] + scene + ["--threads", threads, "--out", files[name]],
                           capture_output=True, text=True)
        check.require(r.returncode == 0, f"the {name} run", r.stderr[-2000:])
    compared = 0
    for other in ("portable", "portable-2-threads"):
        with h5py.File(files["native"], "r") as a, h5py.File(files[other], "r") as b:
            names = ["checkpoints/state", "checkpoints/contact_springs", "checkpoints/contact_ids",
                     "checkpoints/list_positions", "particles/all/position/value", "particles/all/force/value"]
            names += [f"observables/{k}/value" for k in a["observables"]]
            for name in names:
                x, y = np.asarray(a[name]), np.asarray(b[name])
                if x.shape != y.shape or x.tobytes() != y.tobytes():
                    check.fail(f"{name} differs between the native build and the {other} run")
                compared += 1
    print(f"{compared} datasets compared bit for bit")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
