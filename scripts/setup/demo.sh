#!/bin/bash
# The main job. Until the integrated two-robot experiment lands, it runs what already works end to end:
# the zero-copy wiring (a producer and a consumer nodelet in one manager), and says so.
set -eo pipefail
source "$(dirname "$0")/env.sh"
echo "[demo] running: the zero-copy nodelet wiring (launch/zero_copy_wiring.launch) for 5 s, headless"
exec /usr/bin/python3 "$GL_ROOT/bench/zero_copy.py" --seconds 5 --print
