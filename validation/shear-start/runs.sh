#!/usr/bin/env bash
# The shear-start validation runs (issue 26): the same prepared packing (same N, phi, seed),
# started from rest and from the affine flow; a control point without collapse first.
# Run from the repository root; the run files (100 to 400 MB each) stay out of git, their
# latest checkpoints travel as branch files (validation/shear-start/checkpoints/).
S=${DEM_SIM:-./build/tools/dem-sim}
common="--N 8192 --phi 0.75 --attraction 1e-3 --strain 10 --window-start 8 --window-end 10 --threads 1 --checkpoint-wall 600 -q"
for start in rest affine; do
  nice -n 19 $S $common --shear-rate 5e-3 --frame-interval 8000 --shear-start $start --out control-$start.h5 > control-$start.log 2>&1 &
done
wait
for start in rest affine; do
  nice -n 19 $S $common --shear-rate 2e-4 --frame-interval 200000 --shear-start $start --out collapse-$start.h5 > collapse-$start.log 2>&1 &
done
wait
