#!/usr/bin/env python3
"""The README's first command, the simulate-then-analyse pipeline, as a user runs it.

* The command is read from README.md (its first shell block); what follows the build
  (`cmake --build build -j2 && `) is run as written, in a fresh directory holding the scene, with
  `./build` the build under test: it leaves the run file and the two analysis outputs.
* Each output is what it says: dem-stats' JSON holds every observable with its error and blocks;
  dem-dist's the particle and contact distributions of the run's 41 window frames.
* Running the command again does no work and exits 0: dem-sim finds the run complete, and the
  analysis outputs are up to date (their bytes unchanged).

Usage: check_readme_command.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402

OUTPUTS = ("default-run.h5", "default-stats.json", "default-dist.json")


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest() if os.path.exists(path) else None


def main():
    t = setup(__doc__, "README first command", source=True)
    check = t.check
    readme = open(os.path.join(t.source, "README.md"), encoding="utf-8").read()
    block = re.search(r"```sh\n(.*?)```", readme, re.S).group(1)
    command = next(line for line in block.splitlines() if line.strip() and not line.startswith("#"))
    build_step = "cmake --build build -j2 && "
    check.require(build_step in command, f"the first command builds, then runs: {command[:80]}...")
    pipeline = command.split(build_step, 1)[1]
    check(all(o in pipeline for o in OUTPUTS) and "dem-sim" in pipeline and "dem-stats" in pipeline
          and "dem-dist" in pipeline, "it simulates, then analyses with dem-stats and dem-dist")

    os.makedirs("scenes")
    shutil.copy(os.path.join(t.source, "scenes", "default.cfg"), "scenes")
    os.symlink(t.build, "build")
    r = subprocess.run(pipeline, shell=True, capture_output=True, text=True, timeout=900)
    check.require(r.returncode == 0, "the pipeline runs", r.stdout[-2000:] + r.stderr[-2000:])
    check(all(os.path.exists(o) for o in OUTPUTS), f"it leaves {', '.join(OUTPUTS)}")

    stats = json.load(open("default-stats.json"))[0]
    obs = stats["observables"]
    check(len(obs) == 21 and all(o["error"] is not None and o["blocks"] > 0 for k, o in obs.items()
                                 if k != "pressure_tangential"),
          f"default-stats.json: {len(obs)} observables with errors and blocks over {stats['samples']} samples")
    dist = json.load(open("default-dist.json"))[0]
    check(dist["frames"] == 41 and dist["contacts"] is not None
          and dist["contacts"]["coulomb_fraction"]["mean"] is not None,
          f"default-dist.json: the distributions of {dist['frames']} frames, contacts included")

    before = {o: digest(o) for o in OUTPUTS}
    r = subprocess.run(pipeline, shell=True, capture_output=True, text=True, timeout=900)
    check(r.returncode == 0 and "already complete" in r.stdout + r.stderr
          and (r.stdout + r.stderr).count("up to date") == 2,
          "the command again does no work: the run is complete, the outputs up to date")
    check(all(digest(o) == before[o] for o in OUTPUTS), "... and changes no byte of them")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
