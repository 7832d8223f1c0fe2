#!/usr/bin/env bash
# Regenerates docs/accuracy.md and docs/accuracy.png: bench/accuracy/run.sh BUILD_DIR [--quick]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: run.sh BUILD_DIR [--quick]}" && pwd)
mode=${2:-}
docs="$here/../../docs"
tables=$(mktemp)
machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%Y-%m-%d)"
OMP_NUM_THREADS=1 "$build/bench/dem-bench-accuracy" $mode | tee "$tables"
/usr/bin/python3 "$here/report.py" "$tables" "$docs" "$machine"
cp "$tables" "$docs/accuracy-tables.csv"
echo "wrote $docs/accuracy.md, $docs/accuracy.png and $docs/accuracy-tables.csv"
