"""The learning settings group: config/learning.yaml, which launch files load as the learner node's ROS parameters
(with the gesture set's file over it), declared once (gesture_learning.settings). The learner node, the emulator
and the tests read them through LEARNING; the table in docs/LEARNING.md is LEARNING.table().

ROS parameters arrive as whatever the YAML or a `<param>` said: `feedback_timeout: abc` is text,
`table_origin: [0, 1]` has two numbers, `perturb: 'false'` is a non-empty (so true) text. Each is refused with the
source and the key named, which the node reports before it exits, instead of a traceback (or, for the text 'false',
silently meaning true)."""
from gesture_learning.settings import Group, Setting, closed, closed_open, open_closed

KINDS = ('confidence_table', 'thompson', 'elimination', 'bayes')
DAY = 86400.0   # s; caps far beyond any useful timeout, so a typo does not wait for ever

LEARNING = Group('learning', [
    # the gesture set's keys (config/gesture_sets/<name>.yaml, loaded over learning.yaml): no default here
    Setting('gestures', 'texts', [], '', doc="the gesture set's: rows of the confidence table, gesture names exactly "
            "as the recogniser's class names"),
    Setting('reactions', 'texts', [], '', doc="the gesture set's: columns, reaction names, each a primitive of "
            'config/primitives.yaml'),
    Setting('states', 'mapping', {}, doc="the gesture set's emotional states (the mapping), loaded with it; the "
            'learner never reads them'),
    Setting('learner.kind', 'text', 'bayes', choices=KINDS, doc='the learning rule (bayes: best in emulation)'),
    Setting('learner.seed', 'int', 0, range=closed_open(0, 2 ** 32), doc="seed of the learner's own random "
            'choices (tie-breaks, posterior samples)'),
    Setting('learner.confidence_table.c', 'float', 1.0, 'confidence', open_closed(0, 1e6),
            'confidence step per feedback (thesis §7.1)', live=True),
    Setting('learner.thompson.prior_alpha', 'float', 1.0, '', open_closed(0, 1e6), 'Beta prior successes (1: uniform)'),
    Setting('learner.thompson.prior_beta', 'float', 1.0, '', open_closed(0, 1e6), 'Beta prior failures'),
    Setting('learner.thompson.discount', 'float', 1.0, '', open_closed(0, 1), 'per update of a row; < 1 forgets old '
            'evidence (drift)', live=True),
    Setting('learner.elimination.bijection', 'bool', True, doc='a reaction confirmed for one gesture is not tried '
            'for another'),
    Setting('learner.bayes.accuracy', 'float', 0.8, '', closed(0, 1), "the recogniser's accuracy (confusion matrix "
            '/ leave-one-out)'),
    Setting('learner.bayes.reaction_accuracy', 'float_or_null', None, '', closed(0, 1), 'how often the demonstrator '
            'perceives the reaction right; ~ = accuracy'),
    Setting('learner.bayes.feedback_error', 'float', 0.0, '', closed_open(0, 0.5), 'probability the learner '
            'misreads the light'),
    Setting('learner.bayes.hypotheses', 'text', 'bijection', choices=('bijection', 'independent'),
            doc='bijection: each reaction belongs to one gesture'),
    Setting('learner.bayes.discount', 'float', 1.0, '', open_closed(0, 1), 'per update; < 1 tempers old evidence so '
            'the learner follows drift', live=True),
    Setting('learner.bayes.hazard', 'float', 0.001, '', closed_open(0, 1), 'probability per interaction that the '
            'demonstrator changed its mapping (exact Bayes filter for drift; costs < 0.01 rows in emulation)',
            live=True),
    Setting('learner.bayes.policy', 'text', 'greedy', choices=('greedy', 'thompson', 'top_two', 'ids'),
            doc='greedy: the most probable reaction', live=True),
    Setting('persistence.path', 'text', '${ROS_HOME}/gesture_learning/learner_state.json', doc='state file, '
            'rewritten atomically after every update; ${ROS_HOME} defaults to ~/.ros'),
    Setting('node.gesture_topic', 'text', 'gesture', doc='GestureClassification in (relative: in the node\'s '
            'namespace)'),
    Setting('node.light_topic', 'text', 'feedback_light', doc='FeedbackLight in'),
    Setting('node.table_topic', 'text', 'confidence_table', doc='ConfidenceTable out (latched)'),
    Setting('node.marker_topic', 'text', 'learner_markers', doc='visualization_msgs/MarkerArray out (latched)'),
    Setting('node.action', 'text', 'execute_primitive', doc='ExecutePrimitive action server of the learner robot'),
    Setting('node.min_classification_confidence', 'float', 0.0, '', closed(0, 1), 'ignore classifications less '
            'sure than this', live=True),
    Setting('node.min_light_confidence', 'float', 0.5, '', closed(0, 1), 'ignore lights seen less surely than this',
            live=True),
    Setting('node.feedback_timeout', 'float', 20.0, 's', open_closed(0, DAY), 'after the reaction ends; no light by '
            'then: the interaction is dropped'),
    Setting('node.action_timeout', 'float', 60.0, 's', open_closed(0, DAY), 'for the reaction primitive to finish'),
    Setting('node.reaction_latency', 'float', 0.2, 's (simulated)', closed(0, 60), "from a gesture segment's "
            'decision stamp to the start of the reaction to it: a declared latency, so the reaction starts at the '
            "same simulated time however fast this node ran (at least two camera frames: the simulator's decision "
            'margin, docs/SIMULATOR.md)'),
    Setting('node.decide_service', 'text', '/simulator/decide', doc="the simulator's Decide service: this node "
            'answers the decision each gesture segment and each of its reactions opens'),
    Setting('node.decision_wait_s', 'float', 10.0, 's (wall)', open_closed(0, DAY), 'longest wait for the lights up '
            "to a gesture's stamp, or for the simulator to take a goal, before judging or answering without them"),
    Setting('node.ego_motion_settle', 'float', 0.5, 's', closed(0, 3600), 'after its own reaction, during which new '
            'segments are its own motion'),
    Setting('node.light_settle', 'float', 0.5, 's', closed(0, 3600), "after the other robot's light went off (and "
            'before it came on), during which new segments are the light'),
    Setting('node.perturb', 'bool', True, doc="ask the simulator to perturb the reaction's waypoints (thesis ±2 cm)"),
    Setting('node.marker_frame', 'text', 'world', doc='frame of the rviz markers'),
    Setting('node.table_origin', 'point', [0.0, -1.5, 1.5], 'm', doc='where the table grid is drawn in marker_frame'),
    Setting('node.cell_size', 'float', 0.2, 'm', open_closed(0, 100), 'size of one grid cell'),
    Setting('node.light_position', 'point', [1.0, 0.0, 0.75], 'm', doc="sphere above the demonstrator's head in "
            'marker_frame'),
])
