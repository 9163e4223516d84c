# Real-time gesture -> reaction learning (thesis chapter 7): the learner node and the emulator.
# Every key, its type, default, unit, range and meaning: the settings table in docs/LEARNING.md, generated from
# their one declaration (src/gesture_learning/learning/settings.py, LEARNING). This file holds only the values
# that differ from those defaults: none at present, so the learner runs the declared defaults. A key that is not
# declared (a misspelt one) or a value of the wrong type is refused, with this file and the key named.
# Loaded as ROS parameters of the learner node (launch/learner.launch, experiment.launch: <rosparam load>), with
# the gesture set's file (config/gesture_sets/<name>.yaml) loaded over it: the set names the table's rows
# (gestures) and columns (reactions), and may override learner settings; they are written there only.
# Example: learner: {kind: thompson, thompson: {discount: 0.9}}
