#!/usr/bin/env bash
# The hard cases of tests/integration/hard_cases_test.cpp at the paper's size (N = 8192), outside CI:
#   bench/hardcases/run-heavy.sh BUILD_DIR [WORKDIR]
# Each scene must finish (the numerical guard stops a run that becomes non-finite or overlaps
# past overlap-guard); the summary prints the largest overlap and kinetic energy per particle.
set -euo pipefail
build=$(cd "${1:?usage: run-heavy.sh BUILD_DIR [WORKDIR]}" && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work" && cd "$work"
sim="$build/tools/dem-sim"
common=(--N 8192 --sample-interval 200 --threads 2 --window-start 0 --window-end 1000 -q)
run() { local name=$1; shift; echo "== $name"; "$sim" "${common[@]}" "$@" --out "$name.h5" | grep -E "prepared|shear:"; }
run jammed-top-rate      --phi 0.81 --attraction 1e-3 --shear-rate 5e-3 --strain 2
run jammed-ten-times     --phi 0.81 --attraction 1e-3 --shear-rate 5e-2 --strain 2
run dilute-clusters      --phi 0.73 --attraction 1e-3 --shear-rate 1e-3 --strain 3
run relax-near-jamming   --phi 0.81 --steps 0
run relax-dilute         --phi 0.73 --steps 0
/usr/bin/python3 - "$work" <<'PY'
import glob, sys, h5py, numpy as np
for path in sorted(glob.glob(sys.argv[1] + "/*.h5")):
    with h5py.File(path, "r") as f:
        obs = f["observables"]
        n = f["particles/all/id"].shape[0]
        finite = all(np.all(np.isfinite(obs[k]["value"][:])) for k in ("shear_stress", "kinetic_energy", "pressure"))
        print(f"{path.split('/')[-1]:28s} finite={finite} max overlap {obs['max_overlap']['value'][:].max():.3f} d0, "
              f"max KE/N {obs['kinetic_energy']['value'][:].max() / n:.3g}, "
              f"relaxation steps {f['parameters'].attrs.get('prepared-relaxation-steps', -1)}")
PY
