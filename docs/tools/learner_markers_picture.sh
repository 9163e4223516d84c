#!/bin/bash
# Draws docs/images/learning_rviz_markers.png: the learner node's rviz markers (confidence table grid and the
# last feedback light) for a 5 x 5 bayes learner after 120 emulated interactions at 60 % accuracy.
# Needs the built workspace, rviz, xvfb-run and ImageMagick. Usage: bash docs/tools/learner_markers_picture.sh
set -eo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
source "$ROOT/scripts/setup/env.sh"
TMP=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; [ -n "$KEEP" ] || rm -rf "$TMP"' EXIT
cat > "$TMP/learning.yaml" <<YAML
gestures: [hit, hug, wave, point, bow]
reactions: [evade, hug_back, wave_back, look, bow_back]
learner: {kind: bayes, seed: 0, bayes: {accuracy: 0.6}}
persistence: {path: $TMP/state.json}
node: {marker_frame: world, table_origin: [0.0, -1.5, 1.9], light_position: [0.0, -0.1, 1.5]}
YAML
/usr/bin/python3 - "$TMP/learning.yaml" <<'PY'
import sys
import numpy as np
from gesture_learning.learning.session import LearnerSession, load_config
s = LearnerSession(load_config(sys.argv[1]))
rng = np.random.default_rng(0)
K, acc = 5, 0.6
for _ in range(120):   # thesis Algorithm 1 noise, identity mapping
    g = int(rng.integers(K))
    seen = g if rng.random() < acc else (g + int(rng.integers(1, K))) % K
    r = s.reactions.index(s.react(s.gestures[seen]))
    r_seen = r if rng.random() < acc else (r + int(rng.integers(1, K))) % K
    s.feedback(r_seen == g)
print('state after', s.learner.updates, 'updates; best', s.table()[1])
PY
export ROS_MASTER_URI=http://127.0.0.1:11399
roscore -p 11399 > "$TMP/roscore.log" 2>&1 &
sleep 3
rosparam load "$TMP/learning.yaml" /learner/learner   # the learner robot's namespace, as in experiment.launch
"$GL_WS/devel/lib/gesture_learning/learner_node" __ns:=/learner __name:=learner > "$TMP/node.log" 2>&1 &
sleep 3
xvfb-run -a -s "-screen 0 800x600x24" bash -c "rviz -d $ROOT/rviz/learner.rviz > $TMP/rviz.log 2>&1 & sleep 12; import -window root $TMP/shot.png; kill %1" || true
convert "$TMP/shot.png" -trim -resize 640x "$ROOT/docs/images/learning_rviz_markers.png"
echo "wrote docs/images/learning_rviz_markers.png"
