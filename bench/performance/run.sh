#!/usr/bin/env bash
# Regenerates docs/performance.md: bench/performance/run.sh BUILD_DIR [--quick]
# On a data file of one's own: bench/performance/run.sh BUILD_DIR --data FILE [--rates R1,R2] [--out PAGE]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec /usr/bin/python3 "$here/benchmark.py" "$@"
