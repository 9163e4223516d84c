#!/bin/bash
# Runs every benchmark under bench/ and merges their figures into bench/results.json.
set -eo pipefail
source "$(dirname "$0")/env.sh"
exec /usr/bin/python3 "$GL_ROOT/bench/run_benchmarks.py" "$@"
