# Real-time gesture -> reaction learning (thesis chapter 7): the learner node and the emulator.
# Each key's type, default, unit and range: the table in docs/LEARNING.md (learning/settings.py LEARNING).
# Loaded as ROS parameters of the learner node (launch/learner.launch, experiment.launch: <rosparam load>), with
# the gesture set's file (config/gesture_sets/<name>.yaml) loaded over it: the set names the table's rows
# (gestures) and columns (reactions), and may override learner settings; they are written there only.

learner:
  kind: bayes              # confidence_table | thompson | elimination | bayes (bayes: best in emulation)
  seed: 0                  # seed of the learner's own random choices (tie-breaks, posterior samples)
  confidence_table:
    c: 1.0                 # confidence step per feedback (thesis §7.1), confidence units
  thompson:
    prior_alpha: 1.0       # Beta prior successes
    prior_beta: 1.0        # Beta prior failures
    discount: 1.0          # 0..1 per update of a row; < 1 forgets old evidence (drift)
  elimination:
    bijection: true        # a reaction confirmed for one gesture is not tried for another
  bayes:
    accuracy: 0.8          # the recogniser's accuracy (from its confusion matrix / leave-one-out), 0..1
    reaction_accuracy: 0.8 # how often the demonstrator perceives the reaction right, 0..1
    feedback_error: 0.0    # probability the learner misreads the light, 0..0.5
    hypotheses: bijection  # bijection (each reaction belongs to one gesture) | independent
    discount: 1.0          # 0..1 per update; < 1 tempers old evidence so the learner follows drift
    hazard: 0.001          # probability per interaction that the demonstrator changed its mapping (exact Bayes
                           #   filter for drift; costs < 0.01 rows in emulation), 0..1
    policy: greedy         # greedy (most probable reaction) | thompson | top_two | ids

persistence:
  # State file, rewritten atomically after every update; ${ROS_HOME} is ~/.ros unless set
  path: ${ROS_HOME}/gesture_learning/learner_state.json

node:
  gesture_topic: gesture            # GestureClassification in (relative: resolved in the node's namespace)
  light_topic: feedback_light       # FeedbackLight in
  table_topic: confidence_table     # ConfidenceTable out (latched)
  marker_topic: learner_markers     # visualization_msgs/MarkerArray out (latched)
  action: execute_primitive         # ExecutePrimitive action server of the learner robot
  min_classification_confidence: 0.0  # ignore classifications less sure than this, 0..1
  min_light_confidence: 0.5         # ignore lights seen less surely than this, 0..1
  feedback_timeout: 20.0            # s after the reaction ends; no light by then -> interaction dropped
  action_timeout: 60.0              # s for the reaction primitive to finish
  ego_motion_settle: 0.5            # s after its own reaction during which new segments are its own motion
  light_settle: 0.5                 # s after the other robot's light went off (and before it came on) during which new segments are the light
  perturb: true                     # ask the simulator to perturb the reaction's waypoints (thesis ±2 cm)
  marker_frame: world               # frame of the rviz markers
  table_origin: [0.0, -1.5, 1.5]    # m, where the table grid is drawn in marker_frame
  cell_size: 0.2                    # m, size of one grid cell
  light_position: [1.0, 0.0, 0.75]  # m, sphere above the demonstrator's head in marker_frame
