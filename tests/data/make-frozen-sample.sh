#!/usr/bin/env bash
# How the frozen samples were made. They are frozen: never regenerate one; a new schema version
# gets a new sample next to them (run this with the new version, then change `out` and `version`).
#   run-schema-1.0.h5: dem2d 0.1.0, schema 1.0
#   run-schema-1.1.h5: dem2d 0.1.0 with the SIMD kernel, schema 1.1 (checkpoints hold the
#                      neighbour-list record)
#   run-schema-1.2.h5: dem2d 0.1.0 with the sheared-frame skin criterion, schema 1.2 (checkpoints
#                      hold its references)
#   run-schema-1.3.h5: dem2d 0.1.0 with the skin that adapts in large systems, schema 1.3
#                      (checkpoints hold each list's skin; 32 disks, so every skin is 0.3)
#   run-schema-1.4.h5: dem2d 0.1.0 with preparation checkpoints, schema 1.4 (a preparation stopped
#                      by SIGTERM, so /preparation holds its relaxation checkpoint; continued by
#                      --restart, which finished the preparation and the run in the same file):
#     dem-sim --N 64 --phi 0.8 --attraction 1e-3 --shear-rate 1e-2 --steps 100 --relax-ke 1e-11 \
#       --sample-interval 25 --frame-interval 50 --checkpoint-interval 50 --threads 1 --out OUT -q &
#     sleep 0.3; kill -TERM $!; wait $!; dem-sim --restart OUT --steps 150 -q --threads 1
#   run-schema-1.5.h5: dem2d 0.1.0 with each frame's pairs, schema 1.5 (frames by frame-interval at
#                      0, 50, 100, 150 and by frame-strain at 40, 80, 120; attraction and friction,
#                      so /pairs holds contacts and shell pairs):
#     dem-sim --N 64 --phi 0.8 --attraction 1e-3 --shear-rate 1e-2 --steps 150 --relax-ke 1e-4 \
#       --sample-interval 25 --frame-interval 50 --checkpoint-interval 50 --window-start 0 \
#       --window-end 0.003 --frame-strain 0.001 --threads 1 --out OUT -q
#   run-schema-1.6.h5: dem2d 0.1.0 with the shear-start key, schema 1.6 (the 1.5 sample's command
#                      with shear-start = affine: frame 0 holds the affine flow)
set -euo pipefail
B=${1:?usage: make-frozen-sample.sh BUILD_DIR}
out=run-schema-1.6.h5
"$B/tools/dem-sim" --N 64 --phi 0.8 --attraction 1e-3 --shear-rate 1e-2 --steps 150 --relax-ke 1e-4 \
  --sample-interval 25 --frame-interval 50 --checkpoint-interval 50 --window-start 0 \
  --window-end 0.003 --frame-strain 0.001 --shear-start affine --threads 1 --out "$out" -q
h5dump -a /parameters/shear-start "$out" | grep -q affine # fails unless the key is stored
