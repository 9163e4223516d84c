# Real-time gesture -> reaction learning (thesis chapter 7): the learner node and the emulator's defaults.
# Loaded as ROS parameters of the learner node (launch/learner.launch: <rosparam file=... command="load"/>).

# Rows of the confidence table: gesture names exactly as the recogniser's class_names (GestureClassification).
gestures: [hit, hug]
# Columns: reaction names, each a primitive of config/primitives.yaml executed through ExecutePrimitive.
reactions: [evade, hug_back]
# The demonstrator's mapping (thesis §4.1: hit -> evade/block, hug -> hug back). The learner never reads it:
# the demonstrator node and the evaluation do.
expected_mapping: {hit: evade, hug: hug_back}

learner:
  kind: bayes              # confidence_table | thompson | elimination | bayes (default bayes: best in emulation)
  seed: 0                  # seed of the learner's own random choices (tie-breaks, posterior samples)
  confidence_table:
    c: 1.0                 # confidence step per feedback (thesis §7.1), confidence units; default 1.0
  thompson:
    prior_alpha: 1.0       # Beta prior successes, default 1.0 (uniform prior)
    prior_beta: 1.0        # Beta prior failures, default 1.0
    discount: 1.0          # 0..1 per update of a row; < 1 forgets old evidence (drift), default 1.0
  elimination:
    bijection: true        # a reaction confirmed for one gesture is not tried for another, default true
  bayes:
    accuracy: 0.8          # the recogniser's accuracy (from its confusion matrix / leave-one-out), 0..1, default 0.8
    reaction_accuracy: 0.8 # how often the demonstrator perceives the reaction right, 0..1, default = accuracy
    feedback_error: 0.0    # probability the learner misreads the light, 0..0.5, default 0.0
    hypotheses: bijection  # bijection (each reaction belongs to one gesture) | independent, default bijection
    discount: 1.0          # 0..1 per update; < 1 tempers old evidence so the learner follows drift, default 1.0
    hazard: 0.001          # probability per interaction that the demonstrator changed its mapping (exact Bayes
                           #   filter for drift; costs < 0.01 rows in emulation), 0..1, default 0.001
    policy: greedy         # greedy (most probable reaction) | thompson | top_two | ids, default greedy

persistence:
  # State file, rewritten atomically after every update; ${ROS_HOME} defaults to ~/.ros. Default below.
  path: ${ROS_HOME}/gesture_learning/learner_state.json

node:
  gesture_topic: gesture            # GestureClassification in (relative: resolved in the node's namespace)
  light_topic: feedback_light       # FeedbackLight in
  table_topic: confidence_table     # ConfidenceTable out (latched)
  marker_topic: learner_markers     # visualization_msgs/MarkerArray out (latched)
  action: execute_primitive         # ExecutePrimitive action server of the learner robot
  min_classification_confidence: 0.0  # ignore classifications less sure than this, 0..1, default 0.0
  min_light_confidence: 0.5         # ignore lights seen less surely than this, 0..1, default 0.5
  feedback_timeout: 20.0            # s after the reaction ends; no light by then -> interaction dropped, default 20
  action_timeout: 60.0              # s for the reaction primitive to finish, default 60
  ego_motion_settle: 0.5            # s after its own reaction during which new segments are its own motion, default 0.5
  light_settle: 0.5                 # s after the other robot's light went off (and before it came on) during which new segments are the light, default 0.5
  perturb: true                     # ask the simulator to perturb the reaction's waypoints (thesis ±2 cm), default true
  marker_frame: world               # frame of the rviz markers, default world
  table_origin: [0.0, -1.5, 1.5]    # m, where the table grid is drawn in marker_frame, default [0, -1.5, 1.5]
  cell_size: 0.2                    # m, size of one grid cell, default 0.2
  light_position: [1.0, 0.0, 0.75]  # m, sphere above the demonstrator's head in marker_frame, default [1, 0, 0.75]
