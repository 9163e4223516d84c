#!/bin/bash
# Builds the catkin workspace build/ws/ (the package is linked into build/ws/src), tests included.
set -eo pipefail
source "$(dirname "$0")/env.sh"
set -u
mkdir -p "$GL_WS/src" "$ROS_LOG_DIR"
[ -L "$GL_WS/src/gesture_learning" ] || ln -sfn ../../.. "$GL_WS/src/gesture_learning"
# Fresh-clone trap: catkin freezes PYTHONPATH in setup_cached.sh at the first cmake run; the folder must exist.
mkdir -p "$GL_WS/devel/lib/python3/dist-packages"
cd "$GL_WS"
jobs=${GL_JOBS:-$(nproc)}
echo "[build] catkin_make in $GL_WS (-j$jobs)"
catkin_make -j"$jobs" -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=Release > "$GL_WS/build.log" 2>&1 \
  || { tail -60 "$GL_WS/build.log"; echo "[build] FAILED (full log: $GL_WS/build.log)"; exit 1; }
catkin_make -j"$jobs" tests >> "$GL_WS/build.log" 2>&1 \
  || { tail -60 "$GL_WS/build.log"; echo "[build] FAILED building tests (full log: $GL_WS/build.log)"; exit 1; }
grep -E "warning:" "$GL_WS/build.log" | sort -u | head -20 || true
echo "[build] ok: source build/ws/devel/setup.bash, then rosrun gesture_learning <tool>"
