#!/bin/bash
# make demo: the integrated two-robot experiment (hit/hug, thesis §4.1), headless, with the shipped models in
# models/ and a fixed seed. Prints one line per interaction, a summary, and where the report is.
# DEMO_INTERACTIONS (20), DEMO_SEED (1), DEMO_RTF (0 = as fast as possible), GUI (0: headless; 1: rviz) tune it.
set -eo pipefail
source "$(dirname "$0")/env.sh"
interactions=${DEMO_INTERACTIONS:-20}
seed=${DEMO_SEED:-1}
rtf=${DEMO_RTF:-0}   # 0: as fast as the machine goes; the simulator waits for perception (lockstep)
gui=$([ "${GUI:-0}" = 1 ] && echo true || echo false)
run="demo-two-seed${seed}"
mkdir -p "$GL_ROOT/results" "$ROS_HOME/gesture_learning"
rm -f "$ROS_HOME/gesture_learning/learner_state_two_seed${seed}.json"  # a fresh learner: nobody told it anything
log="$GL_ROOT/results/$run.log"
echo "[demo] the hit/hug experiment: the demonstrator shows anger (hit) or happiness (hug); the learner sees it"
echo "[demo] through its camera, reacts (evade, block, hug back) and learns from green/red lights only."
echo "[demo] $interactions interactions, seed $seed, simulated time $([ "$rtf" = 0 ] && echo "as fast as the machine allows" || echo "at ${rtf}x"), $([ "$gui" = true ] && echo rviz || echo headless); full log: $log"
port=$((21000 + RANDOM % 20000))
# headless, the run has a loopback of its own (loopback_only.sh says why); rviz needs the host's display
isolate=$([ "$gui" = true ] && echo env || echo "bash $GL_ROOT/scripts/setup/loopback_only.sh")
ROS_MASTER_URI=http://127.0.0.1:$port $isolate roslaunch -p "$port" gesture_learning experiment.launch gesture_set:=two \
  interactions:="$interactions" seed:="$seed" real_time_factor:="$rtf" gui:="$gui" run:="$run" \
  results_dir:="$GL_ROOT/results" > "$log" 2>&1 &
launch=$!
trap 'kill $launch 2>/dev/null || true' INT TERM
# the monitor's lines: one per interaction, then the summary and the report's path
tail -n +1 -F "$log" 2>/dev/null --pid=$launch | grep --line-buffered -E "^\[ *[0-9]+\] shown|^\[experiment\]|FATAL|cannot classify" || true
wait $launch || true
report="$GL_ROOT/results/$run/report.md"
[ -f "$report" ] || { echo "[demo] FAILED: no report was written (see $log)"; exit 1; }
echo "[demo] done: $report"
