#!/usr/bin/env bash
# The README's figures (docs/images/figure-*.png) from a small campaign, with the project's own
# commands: 24 runs of 256 disks (phi 0.78, 0.80; f_c = 0, 1e-4, 1e-3; four rates) sheared to
# strain 1 and averaged over 0.5 to 1 (a few minutes on 2 cores), dem-collect, dem-dist, and the
# figure scripts. Far too short for physics: it shows what each figure looks like.
#
# Usage: scripts/figures/readme-figures.sh BUILD_DIR WORKDIR
# WORKDIR keeps the runs: a second call finds them complete and only redraws.
set -euo pipefail
build=$(realpath "$1")
mkdir -p "$2"
work=$(realpath "$2")
here=$(dirname "$(realpath "$0")")
images=$(realpath "$here/../../docs/images")
mkdir -p "$images"
cd "$work"
for phi in 0.78 0.80; do for a in 0 1e-4 1e-3; do for rate in 1e-3 3e-3 1e-2 3e-2; do
  echo "$build/tools/dem-sim -q --N 256 --phi $phi --attraction $a --shear-rate $rate --strain 1 --window-start 0.5 --window-end 1 --frame-strain 0.05 --sample-interval 20 --threads 1 --out run_phi${phi}_a${a}_r${rate}.h5"
done; done; done | xargs -P 2 -I{} sh -c "{} > /dev/null"
"$build/tools/dem-collect" run_*.h5 --out table.csv
"$build/tools/dem-dist" run_phi0.80_a0_r1e-3.h5 run_phi0.78_a1e-3_r1e-3.h5 run_phi0.78_a1e-3_r3e-2.h5 \
  --out dist.json
for figure in flow_curves stress_budget rate_response state_map; do
  /usr/bin/python3 "$here/$figure.py" table.csv --dpi 80 --force --out "$images/figure-${figure//_/-}"
done
/usr/bin/python3 "$here/distributions.py" dist.json --dpi 80 --force --out "$images/figure-distributions" \
  --label "dry, φ 0.80, rate 1e-3" --label "f_c 1e-3, φ 0.78, rate 1e-3" --label "f_c 1e-3, φ 0.78, rate 3e-2"
rm -f "$images"/figure-*.pdf # the README shows the PNGs; the PDFs are for papers
