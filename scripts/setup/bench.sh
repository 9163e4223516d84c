#!/bin/bash
# Runs every benchmark under bench/ and merges their figures into bench/results.json.
# The soak (bench/soak.py, 500 interactions, about 30 minutes) is opt-in: GL_BENCH_SOAK=1 make bench, or --soak here.
set -eo pipefail
source "$(dirname "$0")/env.sh"
exec /usr/bin/python3 "$GL_ROOT/bench/run_benchmarks.py" "$@"
