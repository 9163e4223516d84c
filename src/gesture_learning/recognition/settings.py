"""The settings groups of the dataset nodes, declared once (gesture_learning.settings): perform_gestures (PERFORMER:
launch/record_gestures.launch, the rostest sim_recognition) and playback_monitor (PLAYBACK: launch/playback.launch).
Each node reads its private ROS parameters through its group, so a misspelt parameter or one of the wrong type
ends the node at start with the parameter named; the tables in docs/RECOGNITION.md are PERFORMER.table() and
PLAYBACK.table().

The performer's three limits are the experiment's (experiment/settings.py) in another node: the simulator must come
up (experiment.simulator_timeout_s), no primitive may take longer than a gesture may (experiment.gesture_timeout),
and a primitive this long past its expected duration is stuck (experiment.primitive_overrun_s); their defaults are
taken from there, not written again."""
from gesture_learning.experiment.settings import EXPERIMENT
from gesture_learning.settings import Group, Setting, closed, closed_open, open_closed

DAY = 86400.0   # s; caps far beyond any useful time, so a typo does not wait for ever

PERFORMER = Group('performer', [
    Setting('perform', 'text', 'gestures', choices=('gestures', 'reactions'), doc="which list of the gesture set "
            'the robot performs (reactions: the learner, for the reaction recogniser)'),
    Setting('trials', 'int', 20, 'rounds', closed(1, 1_000_000), 'rounds, each a seeded shuffle of every primitive'),
    Setting('seed', 'int', 1, '', closed_open(0, 2 ** 32), "seeds the shuffles and every execution's perturbation"),
    Setting('pause', 'float', 1.5, 's (simulated)', closed(0, DAY), 'stillness between executions'),
    Setting('perturb', 'bool', True, doc="perturb each execution's waypoints (thesis ±2 cm)"),
    Setting('first_start', 'float', 8.0, 's (simulated)', closed(0, DAY), 'when the first execution starts (an '
            'idle start first, in which background models and segmentation settle); fixed, so a recording of the '
            'same seed repeats frame for frame'),
    Setting('server_timeout_s', 'float', EXPERIMENT.default('experiment.simulator_timeout_s'), 's (wall)',
            open_closed(0, DAY), "the simulator's action server must be up this long after start-up, else the "
            'recording ends (FATAL)'),
    Setting('longest_primitive_s', 'float', EXPERIMENT.default('experiment.gesture_timeout'), 's (simulated)',
            open_closed(0, DAY), 'a primitive of the set taking longer (last waypoint + return) is refused at start'),
    Setting('primitive_overrun_s', 'float', EXPERIMENT.default('experiment.primitive_overrun_s'), 's (simulated)',
            open_closed(0, DAY), 'an execution still running this long past its expected duration is cancelled '
            '(failed)'),
    Setting('shutdown_when_done', 'bool', True, doc='shut the launch down after the last execution'),
    Setting('drain_s', 'float', 3.0, 's (wall)', closed(0, DAY), 'before that shutdown: time for the recorder '
            '(another process) to write the last images and events'),
])
# The performer's own wiring from the launch file, read by the node itself: the gesture set's file (required), the
# primitives file the simulator runs (optional: without it nothing is checked or timed), and a topic whose
# subscriber it waits for (optional: the recorded camera)
PERFORMER_WIRING = ('gesture_set_file', 'primitives_file', 'wait_for_subscriber')

PLAYBACK = Group('playback', [
    Setting('performer', 'text', 'demonstrator', doc='the robot whose executions (/primitive_events) are the ground '
            'truth'),
    Setting('idle_s', 'float', 4.0, 's (wall)', open_closed(0, DAY), 'the clock standing still this long means the '
            'bag is over: the accuracy is printed and the node ends'),
    Setting('gesture_topic', 'text', 'gesture', doc="GestureClassification in: the playback's (relative: in the "
            "node's namespace)"),
    Setting('recorded_topic', 'text', 'recorded_gesture', doc='GestureClassification in: those recorded during an '
            'experiment (its bag), compared with the playback\'s'),
])
