#!/usr/bin/env bash
# Regenerates docs/performance.md: bench/performance/run.sh BUILD_DIR [--quick]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec /usr/bin/python3 "$here/benchmark.py" "$@"
