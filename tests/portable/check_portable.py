#!/usr/bin/env python3
"""The portable build (-DDEM_NATIVE=OFF: baseline x86-64, SSE2, no AVX-512) must build without
warnings and give bit for bit the results of the native build: the pair kernel's lanes are plain
IEEE operations however wide the host's vectors are.

Configures and builds dem-sim in WORKDIR/build with DEM_NATIVE=OFF, runs one cohesive, frictional,
sheared scene (preparation included) with both builds (the portable one also on two threads), and
compares every checkpoint state, spring and observable exactly.

Usage: check_portable.py BUILD_DIR SOURCE_DIR --workdir DIR
"""
import argparse
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("source")
    ap.add_argument("--workdir", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    portable = os.path.join(args.workdir, "build")
    configure = subprocess.run(["cmake", "-S", args.source, "-B", portable, "-DCMAKE_BUILD_TYPE=Release",
                                "-DDEM_NATIVE=OFF", "-DDEM_BUILD_TESTS=OFF"], capture_output=True, text=True)
    if configure.returncode != 0:
        sys.exit("FAIL configure the portable build:\n" + configure.stdout[-2000:] + configure.stderr[-2000:])
    build = subprocess.run(["cmake", "--build", portable, "-j2", "--target", "dem-sim"], capture_output=True, text=True)
    out = build.stdout + build.stderr
    if build.returncode != 0:
        sys.exit("FAIL build the portable dem-sim:\n" + out[-3000:])
    failures = []
    if "warning" in out:
        failures.append("the portable build prints warnings:\n" + "\n".join(l for l in out.splitlines() if "warning" in l)[:2000])
    objdump = subprocess.run(["objdump", "-d", os.path.join(portable, "tools", "dem-sim")], capture_output=True, text=True)
    if objdump.returncode == 0 and "zmm" in objdump.stdout:
        failures.append("the portable dem-sim contains AVX-512 (zmm) instructions")

    scene = ["--N", "256", "--phi", "0.8", "--attraction", "1e-3", "--shear-rate", "1e-2", "--relax-ke", "1e-4",
             "--steps", "400", "--sample-interval", "50", "--frame-interval", "200", "--checkpoint-interval", "100",
             "-q"]
    files = {}
    # The portable build also on two threads: its team steps pack the halo with SSE2 stores.
    runs = (("native", args.build, "1"), ("portable", portable, "1"), ("portable-2-threads", portable, "2"))
    for name, b, threads in runs:
        files[name] = os.path.join(args.workdir, f"{name}.h5")
        r = subprocess.run([os.path.join(b, "tools", "dem-sim")] + scene + ["--threads", threads, "--out", files[name]],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL the {name} run:\n{r.stderr[-2000:]}")
    compared = 0
    for other in ("portable", "portable-2-threads"):
        with h5py.File(files["native"], "r") as a, h5py.File(files[other], "r") as b:
            names = ["checkpoints/state", "checkpoints/contact_springs", "checkpoints/contact_ids",
                     "checkpoints/list_positions", "particles/all/position/value", "particles/all/force/value"]
            names += [f"observables/{k}/value" for k in a["observables"]]
            for name in names:
                x, y = np.asarray(a[name]), np.asarray(b[name])
                if x.shape != y.shape or x.tobytes() != y.tobytes():
                    failures.append(f"{name} differs between the native build and the {other} run")
                compared += 1
    for f in failures:
        print("FAIL", f)
    print(f"{compared} datasets compared bit for bit; {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
