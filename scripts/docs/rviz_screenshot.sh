#!/bin/bash
# Takes a headless screenshot of rviz (Xvfb) while a launch file runs, for the README.
# usage: bash scripts/docs/rviz_screenshot.sh OUT.png WAIT_SECONDS LAUNCH_FILE [launch args...]
#   e.g. bash scripts/docs/rviz_screenshot.sh docs/images/rviz_experiment.png 40 experiment.launch gui:=true
set -eo pipefail
out=$(realpath -m "$1"); wait_s=$2; launch=$3; shift 3
source "$(dirname "$0")/../setup/env.sh"
display=:$((90 + RANDOM % 9))
Xvfb "$display" -screen 0 1400x900x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $launch_pid $xvfb 2>/dev/null || true' EXIT
export DISPLAY=$display
port=$((20000 + RANDOM % 20000))
ROS_MASTER_URI=http://127.0.0.1:$port roslaunch -p "$port" gesture_learning "$launch" "$@" > "$ROS_LOG_DIR/screenshot_launch.log" 2>&1 &
launch_pid=$!
sleep "$wait_s"
import -window root "$out"
echo "wrote $out"
