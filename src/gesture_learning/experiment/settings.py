"""The experiment settings group: config/experiment.yaml, which experiment.launch loads (<rosparam>) into both the
demonstrator node and the experiment monitor, declared once (gesture_learning.settings). Both nodes read their
parameters through EXPERIMENT; the table in docs/ARCHITECTURE.md is EXPERIMENT.table().

Each node also gets a few parameters of its own from the launch file (the gesture set's file, the primitives
file, topic and robot names): those are its wiring (DEMONSTRATOR_WIRING, MONITOR_WIRING; the nodes read them
themselves), skipped here; any other key is refused, so a misspelt setting ends the run at start."""
from gesture_learning.settings import Group, Setting, closed, closed_open, open_closed

DAY = 86400.0   # s; caps far beyond any useful time, so a typo does not wait for ever

EXPERIMENT = Group('experiment', [
    Setting('experiment.gesture_set', 'text', 'two', doc='config/gesture_sets/<name>.yaml: states, gestures, '
            'reactions'),
    Setting('experiment.interactions', 'int', 20, '', closed(1, 1_000_000), 'interactions before the monitor writes '
            'the report and the run ends'),
    Setting('experiment.seed', 'int', 1, '', closed_open(0, 2 ** 32), "seeds the demonstrator's choices and the "
            "primitives' perturbations"),
    Setting('experiment.feedback_duration', 'float', 2.0, 's (simulated)', open_closed(0, DAY), 'how long the '
            'demonstrator keeps its LEDs lit'),
    Setting('experiment.gesture_timeout', 'float', 15.0, 's (simulated)', open_closed(0, DAY), 'give up waiting for a '
            'reaction after this long; a gesture or reaction taking longer (config/primitives.yaml) is refused at '
            'start'),
    Setting('experiment.primitive_overrun_s', 'float', 5.0, 's (simulated)', open_closed(0, DAY), 'a primitive still '
            'running this long past its expected duration (last waypoint + return) is stuck: the demonstrator '
            'cancels its gesture, and the monitor reports it'),
    Setting('experiment.reaction_perception', 'text', 'vision', doc='vision, oracle or noisy:P (P = probability '
            'the reaction is seen right)'),
    Setting('experiment.pause_between', 'float', 1.0, 's (simulated)', closed(0, DAY), 'idle time between '
            'interactions (lets segmentation close)'),
    Setting('experiment.feedback_latency', 'float', 0.2, 's (simulated)', closed(0, 60), 'from the decision stamp '
            "of the segment in which the demonstrator saw the reaction to its light: a declared latency, so the "
            "light comes at the same simulated time however fast its node ran (at least two camera frames: the "
            "simulator's decision margin, docs/SIMULATOR.md)"),
    Setting('experiment.decide_service', 'text', '/simulator/decide', doc="the simulator's Decide service: the "
            'demonstrator answers the decision each of its gestures, its reaction timeouts and the learner\'s '
            'segments it sees open (docs/SIMULATOR.md, Decisions)'),
    Setting('experiment.pending_decisions_topic', 'text', '/simulator/pending_decisions', doc='PendingDecisions in: '
            'what the simulator waits for (the demonstrator decides "no reaction" only when it waits for its '
            'timeout)'),
    Setting('experiment.start_settle', 'float', 2.0, 's (simulated)', closed(0, DAY), "from the simulated start "
            "(the simulator's start_time; without its decision barrier: both perceptions' first feature graph) to "
            "the first gesture: longer than perception's background warm-up (motion/warmup_s)"),
    Setting('experiment.startup_retry_s', 'float', 5.0, 's (wall)', open_closed(0, DAY), 'at start-up, subscribe again '
            'to a topic that sent nothing for this long (a connection can close as it opens; rospy does not '
            'reopen it)'),
    Setting('experiment.startup_timeout_s', 'float', 120.0, 's (wall)', open_closed(0, DAY), 'the demonstrator gives '
            "up (FATAL, exit 1) if the learner's table or a perception's feature graphs have not come by then"),
    Setting('experiment.simulator_timeout_s', 'float', 20.0, 's (wall)', open_closed(0, DAY), 'the simulator must '
            'come up (simulated clock, execute_primitive action server) this long after start-up, else the monitor '
            'ends the run with that problem and the demonstrator gives up'),
    Setting('silence_s', 'float', 2.0, 's (simulated)', open_closed(0, DAY), 'monitor: without feature graphs from a '
            'robot this long, its perception is silent'),
    Setting('interaction_timeout_s', 'float', 120.0, 's (simulated)', open_closed(0, DAY), 'monitor: without an '
            'interaction this long (before the first: since both perceptions came up), the demonstrator is stuck '
            'or dead; the run ends'),
    Setting('stall_wall_s', 'float', 5.0, 's (wall)', open_closed(0, DAY), 'monitor: this long without feature graphs '
            "from any robot, it asks whether the simulator's process (the /clock publisher) still runs, and ends "
            'the run only if it does not: a loaded machine delays graphs, a dead manager refuses connections'),
])

# Each node's own parameters from the launch file (experiment.launch, the rostests), beside config/experiment.yaml
DEMONSTRATOR_WIRING = ('gesture_set_spec', 'primitives_file', 'learner_robot', 'learner_ready_topic',
                       'perception_ready_topics')
MONITOR_WIRING = ('gesture_set_spec', 'primitives_file', 'learner_kind', 'real_time_factor', 'results_dir', 'run',
                  'learner_robot', 'demonstrator_robot')
