"""The experiment monitor: joins what the demonstrator, the learner and the simulator's ground truth say about
each interaction, prints one line per interaction, and writes results/<run>/ (report.md with pictures) at the end.

It observes only; nothing in the loop waits for it. Besides what RunHealth tells apart, it ends a run that cannot
work: a simulator that never came up (no simulated clock within experiment/simulator_timeout_s), one whose process
is gone (perception silent, and nothing answers at the /clock publisher's address), and a primitives file that
lacks or cannot run the gesture set's primitives; and it reports a primitive that runs past its deadline.

Diagnostics: RunHealth.statuses on /diagnostics (diagnostic_updater, once a wall second, so a stalled simulated
clock does not silence them): "experiment_monitor: run", ": demonstrator" (ERROR when stuck), ": learner" (WARN after
a restart that resumed the table, ERROR after one that lost it), ": perception of <robot>", ": recognition of
<robot>"."""
import functools
import os
import socket
import threading
import time
import xmlrpc.client

import diagnostic_updater
import rosgraph
import rospy

from gesture_learning.experiment.demonstrator import ExperimentConfigError, read_states
from gesture_learning.experiment.health import Problem, RunHealth
from gesture_learning.experiment.settings import EXPERIMENT, MONITOR_WIRING
from gesture_learning.settings import SettingsError
from gesture_learning.ros.demonstrator_bridge import (PrimitiveDeadlines, check_primitives,
                                                      repertoire)
from gesture_learning.experiment.report import Interaction as Record
from gesture_learning.experiment.report import summarise, write_report
from gesture_learning.msg import ConfidenceTable, FeatureGraph, GestureClassification, Interaction, PrimitiveEvent


def best_per_gesture(table):
    if table is None:
        return {}
    return {g: (table.reactions[b] if 0 <= b < len(table.reactions) else None)
            for g, b in zip(table.gestures, table.best)}


class _TimeoutTransport(xmlrpc.client.Transport):
    """XML-RPC over HTTP with a socket timeout: a stopped process must not block the monitor's watch."""

    def __init__(self, timeout_s):
        super().__init__()
        self.timeout_s = timeout_s

    def make_connection(self, host):
        connection = super().make_connection(host)
        connection.timeout = self.timeout_s
        return connection


def publisher_alive(caller_id, topic, timeout_s=5.0):
    """Is a process that publishes `topic` still running? True if one answers at its XML-RPC address; False if
    the master lists none or every one's address refuses the connection (nothing listens there: the process is
    gone, whether it unregistered or not); None if one did not answer within timeout_s (a slow or stopped
    process: not known)."""
    master = rosgraph.Master(caller_id)
    publishers, _, _ = master.getSystemState()
    nodes = next((nodes for t, nodes in publishers if t == topic), [])
    unknown = False
    for node in nodes:
        try:
            uri = master.lookupNode(node)
            xmlrpc.client.ServerProxy(uri, transport=_TimeoutTransport(timeout_s)).getPid(caller_id)
            return True
        except (rosgraph.MasterError, ConnectionRefusedError):
            continue
        except (OSError, socket.timeout, xmlrpc.client.Error):
            unknown = True
    return None if unknown else False


class ExperimentMonitor:
    def __init__(self):
        p = rospy.get_param('~')
        try:
            cfg = EXPERIMENT.read(p, f'ROS parameters under {rospy.resolve_name("~")}', ignore=MONITOR_WIRING)
            states = read_states(p.get('gesture_set_spec', {}), f"gesture set parameters {rospy.resolve_name('~gesture_set_spec')}")
        except (SettingsError, ExperimentConfigError) as e:
            rospy.logfatal(f'experiment_monitor: {e}')
            raise SystemExit(2)
        exp = cfg['experiment']
        self.expected = {s.gesture: s.reactions for s in states}
        self.interactions = exp['interactions']
        self.parameters = {'gesture_set': exp['gesture_set'], 'seed': exp['seed'],
                           'interactions': self.interactions, 'learner': p.get('learner_kind', 'unknown'),
                           'reaction_perception': exp['reaction_perception'],
                           'real_time_factor': p.get('real_time_factor')}
        run = p.get('run') or time.strftime('%Y%m%d-%H%M%S') + f"-{self.parameters['gesture_set']}-seed{self.parameters['seed']}"
        self.parameters['run'] = run
        self.folder = os.path.join(p.get('results_dir', 'results'), run)
        self.learner_robot = str(p.get('learner_robot', 'learner'))
        self.demonstrator_robot = str(p.get('demonstrator_robot', 'demonstrator'))
        self.lock = threading.Lock()
        self.records = []
        self.pending = None             # Interaction msg waiting for the learner's table update
        self.feedback_duration = exp['feedback_duration']
        self.pending_grace_s = exp['gesture_timeout']
        self.first_start = None         # simulated start of the first gesture: the run's simulated origin
        self.recognitions = []          # learner's GestureClassifications
        self.reactions = []             # learner's PrimitiveEvent STARTED (ground truth)
        self.table = None
        self.wall0 = time.time()
        self.sim0 = None
        self.done = threading.Event()
        self.health = RunHealth([self.learner_robot, self.demonstrator_robot], cfg['silence_s'],
                                cfg['interaction_timeout_s'])
        self.stall_wall_s = cfg['stall_wall_s']
        self.simulator_timeout_s = exp['simulator_timeout_s']
        self.gesture_timeout_s = exp['gesture_timeout']
        overrun_s = exp['primitive_overrun_s']
        self.last_output_wall = None    # wall time of the last feature graph of any robot
        self.running = {}               # (robot, execution_id) -> STARTED PrimitiveEvent, until its ENDED
        self.overrun_reported = set()
        # The primitives the simulator runs, checked before anything moves: a file that lacks the set's gestures or
        # reactions, or has one longer than an interaction allows, makes every interaction fail (the simulator
        # refuses each goal for them, or the robot stays busy), and the run would end with "problems: none".
        self.deadlines = None
        primitives_file = p.get('primitives_file', '')
        gestures, reactions = repertoire(p.get('gesture_set_spec', {}), states)
        if primitives_file:
            bad = check_primitives(primitives_file, gestures, reactions, self.gesture_timeout_s)
            if bad:
                self.abort(0.0, f'{bad}; the run ends here')
            else:
                self.deadlines = PrimitiveDeadlines(primitives_file, overrun_s)
        else:
            rospy.logwarn('experiment_monitor: no ~primitives_file: primitives are neither checked nor timed')
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID('none')
        for name in self.health.statuses(0.0):
            self.updater.add(name, functools.partial(self.diagnose, name))
        threading.Thread(target=self.publish_diagnostics, daemon=True).start()
        threading.Thread(target=self.watch_wall_clock, daemon=True).start()
        for robot in (self.learner_robot, self.demonstrator_robot):
            rospy.Subscriber(f'/{robot}/features', FeatureGraph, self.on_features, callback_args=robot, queue_size=5)
        rospy.Subscriber(p.get('demonstrator_gesture_topic', f'/{self.demonstrator_robot}/gesture'),
                         GestureClassification, self.on_demonstrator_recognition, queue_size=10)
        rospy.Subscriber('/experiment/interaction', Interaction, self.on_interaction, queue_size=10)
        rospy.Subscriber(p.get('learner_gesture_topic', '/learner/gesture'), GestureClassification,
                         self.on_recognition, queue_size=10)
        rospy.Subscriber(p.get('learner_table_topic', '/learner/confidence_table'), ConfidenceTable, self.on_table,
                         queue_size=10)
        rospy.Subscriber(p.get('events_topic', '/primitive_events'), PrimitiveEvent, self.on_event, queue_size=50)
        rospy.Timer(rospy.Duration(0.5), self.on_timer)

    def problem(self, p):
        if p is not None:
            rospy.logwarn(f'experiment: {p.what}')
            print(f'[experiment] PROBLEM at {p.sim_time:.2f} s: {p.what}', flush=True)

    def abort(self, t, what):
        """A problem that ends the run (RunHealth has no method for these: the simulator missing, the primitives
        file unusable). Lock held, or before the callbacks start."""
        p = Problem(t, what)
        self.health.problems.append(p)
        self.health.aborted = True
        self.problem(p)
        self.done.set()

    def simulator_never_started(self, wall_s, ended=False):
        why = ('the roslaunch output has its reason: "Simulator: cannot start: ..."' +
               (', or the FATAL line of the node that ended the run' if ended else ''))
        return (f'the simulator did not start: no simulated clock in {wall_s:.0f} s (wall) '
                f'(experiment/simulator_timeout_s: {self.simulator_timeout_s:.0f} s; {why}); the run ends here')

    def diagnose(self, name, stat):
        """One diagnostic task (called by publish_diagnostics, under the lock)."""
        level, message, values = self.health.statuses(rospy.Time.now().to_sec())[name]
        stat.summary(level, message)
        for k, v in values.items():
            stat.add(k, v)
        return stat

    def publish_diagnostics(self):
        while not rospy.is_shutdown():
            time.sleep(1.0)
            with self.lock:
                self.updater.force_update()

    def watch_wall_clock(self):
        """When the simulator dies, simulated time stops and no sim-time timer fires: watch the wall clock.

        Silence on the wall clock alone does not tell a dead simulator from a loaded machine (a frame may take
        seconds), so after stall_wall_s without feature graphs the monitor asks whether the process publishing
        /clock still runs, and ends the run only when it does not. Before the first simulated clock message the
        simulator has experiment/simulator_timeout_s to come up."""
        waiting_said = False
        while not rospy.is_shutdown() and not self.done.is_set():
            time.sleep(1.0)
            with self.lock:
                last = self.last_output_wall
            if rospy.get_rostime().is_zero():
                waited = time.time() - self.wall0
                if waited > self.simulator_timeout_s:
                    with self.lock:
                        if not self.done.is_set():
                            self.abort(0.0, self.simulator_never_started(waited))
                continue
            if last is None or time.time() - last <= self.stall_wall_s:
                waiting_said = False
                continue
            alive = publisher_alive(rospy.get_name(), '/clock')   # outside the lock: it asks other processes
            with self.lock:
                silent = time.time() - last
                if self.last_output_wall != last or self.done.is_set():
                    continue   # graphs came meanwhile, or the run ended
                if alive is False:
                    self.problem(self.health.stalled(rospy.Time.now().to_sec(), silent))
                    self.done.set()
                elif not waiting_said:
                    rospy.loginfo(f'experiment_monitor: no perception output for {silent:.0f} s (wall), but the '
                                  f'simulator {"runs" if alive else "did not answer in time"}: a loaded machine; '
                                  f'waiting')
                    waiting_said = True

    def on_features(self, msg, robot):
        with self.lock:
            self.last_output_wall = time.time()
            self.problem(self.health.perception_alive(robot, msg.header.stamp.to_sec()))

    def on_recognition(self, msg):
        with self.lock:
            self.recognitions.append(msg)
            self.problem(self.health.classification(self.learner_robot, rospy.Time.now().to_sec(), msg.valid, msg.error))

    def on_demonstrator_recognition(self, msg):
        with self.lock:
            self.problem(self.health.classification(self.demonstrator_robot, rospy.Time.now().to_sec(), msg.valid,
                                                    msg.error))

    def on_table(self, msg):
        with self.lock:
            self.table = msg
            if msg.event != ConfidenceTable.LIGHT_OFF:   # a start, or an update: counted by RunHealth
                self.problem(self.health.learner_table(rospy.Time.now().to_sec(), msg.updates))
            # the learner publishes its table again when it sees the light go off: that one is the interaction's
            elif self.pending and msg.header.stamp >= self.pending[0].header.stamp + \
                    rospy.Duration(self.feedback_duration):
                self.finalise()

    def on_event(self, msg):
        with self.lock:
            if self.sim0 is None:
                self.sim0 = msg.header.stamp.to_sec()
            key = (msg.robot, msg.execution_id)
            if msg.phase == PrimitiveEvent.STARTED:
                self.running[key] = msg
            else:
                self.stopped_late(self.running.pop(key, None), msg)
            if msg.robot == self.learner_robot and msg.phase == PrimitiveEvent.STARTED:
                self.reactions.append(msg)
            if msg.robot == self.demonstrator_robot and msg.phase == PrimitiveEvent.STARTED and self.first_start is None:
                self.first_start = msg.header.stamp.to_sec()

    def on_interaction(self, msg):
        with self.lock:
            if self.pending:
                self.finalise()
            self.pending = (msg, rospy.Time.now())
            self.health.interaction(rospy.Time.now().to_sec())

    def on_timer(self, _):
        with self.lock:
            for p in self.health.tick(rospy.Time.now().to_sec()):
                self.problem(p)
            self.check_overruns(rospy.Time.now().to_sec())
            # The interaction is recorded with the learner's table as it stands when the light goes off (it
            # publishes it then, see on_table); a learner that never saw the light: a while after the light ended.
            if self.pending and rospy.Time.now() - self.pending[0].header.stamp > \
                    rospy.Duration(self.feedback_duration + self.pending_grace_s):
                self.finalise()
            if len(self.records) >= self.interactions and not self.done.is_set():
                self.done.set()
            elif not self.done.is_set():
                overdue = self.health.interaction_overdue(rospy.Time.now().to_sec())
                if overdue:
                    self.problem(overdue)
                    self.done.set()

    def check_overruns(self, now):
        """A primitive still running past its deadline (its expected duration from the primitives file plus
        experiment/primitive_overrun_s) is reported once: the robot is stuck in it. Its sender cancels it (the
        demonstrator its gestures at that deadline; the learner its reactions after its node/action_timeout)."""
        if self.deadlines is None:
            return
        for key, started in self.running.items():
            if key in self.overrun_reported:
                continue
            deadline = self.deadlines.deadline_s(started.primitive)
            ran = now - started.header.stamp.to_sec()
            if deadline is not None and ran > deadline:
                self.overrun_reported.add(key)
                p = Problem(now, f"{started.robot}'s primitive {started.primitive!r} (execution {started.execution_id}) "
                                 f'has run {ran:.1f} s, past its deadline of {deadline:.1f} s (expected duration '
                                 f'{self.deadlines.expected_s(started.primitive):.1f} s + primitive_overrun_s): the '
                                 f'robot is stuck in it')
                self.health.problems.append(p)
                self.problem(p)

    def stopped_late(self, started, ended):
        """A primitive that failed after its expected duration was stopped (cancelled by its sender at its
        deadline, or aborted): reported, unless check_overruns already saw it running past its deadline (the
        cancel and the monitor's timer race for the same instant)."""
        if started is None or ended.success or self.deadlines is None:
            return
        key = (started.robot, started.execution_id)
        expected = self.deadlines.expected_s(started.primitive)
        ran = (ended.header.stamp - started.header.stamp).to_sec()
        if key in self.overrun_reported or expected is None or ran <= expected:
            return
        self.overrun_reported.add(key)
        p = Problem(ended.header.stamp.to_sec(),
                    f"{started.robot}'s primitive {started.primitive!r} (execution {started.execution_id}) ran past its "
                    f'expected duration of {expected:.1f} s and was stopped after {ran:.1f} s (cancelled at its '
                    f'deadline, or aborted)')
        self.health.problems.append(p)
        self.problem(p)

    def finalise(self):
        msg, _ = self.pending
        self.pending = None
        start, end = msg.gesture_start, msg.gesture_end
        rec = self.recognition_of(start, end)
        # The learner reacts to the gesture it saw; it may start while the demonstrator is still settling into its
        # rest pose (its segmenter ends a gesture when the motion has all but stopped), so before `end`: the
        # latency is then negative. It never reacts during the gesture's main part (it is idle, waiting).
        reaction = next((e for e in self.reactions if e.header.stamp >= start), None)
        # the run's times are simulated and taken from stamps, so that the record is the same however loaded the
        # machine was (wall_time is kept for the real-time factor in summary.json, not in interactions.jsonl)
        origin = self.first_start if self.first_start is not None else start.to_sec()
        record = Record(
            index=msg.index, state=msg.state, gesture_shown=msg.gesture,
            gesture_recognised=(rec.label if rec and rec.valid else None),
            recognition_confidence=(rec.confidence if rec and rec.valid else 0.0),
            reaction=reaction.primitive if reaction else None, reaction_perceived=msg.reaction_seen or None,
            light='green' if msg.right else 'red', table_best=best_per_gesture(self.table),
            gesture_end=end.to_sec(), reaction_start=reaction.header.stamp.to_sec() if reaction else float('nan'),
            wall_time=time.time() - self.wall0, sim_time=msg.header.stamp.to_sec() - origin,
            reaction_confidence=msg.reaction_confidence)
        self.records.append(record)
        self.recognitions = [r for r in self.recognitions if r.segment.end > end]
        self.reactions = [e for e in self.reactions if e.header.stamp > (reaction.header.stamp if reaction else end)]
        row = ', '.join(f'{g}→{b or "?"}' for g, b in record.table_best.items())
        print(f'[{record.index:3d}] shown {record.gesture_shown:<10} recognised {record.gesture_recognised or "—":<10} '
              f'reaction {record.reaction or "—":<10} light {record.light.upper():<5} table {row}', flush=True)

    def recognition_of(self, start, end):
        """The learner's classification of the gesture shown in [start, end]: the segment overlapping it most
        (segments of the learner's own motion come after the gesture, and overlap it little or not at all)."""
        def overlap(r):
            return min(r.segment.end, end).to_sec() - max(r.segment.start, start).to_sec()
        candidates = [r for r in self.recognitions if overlap(r) > 0]
        return max(candidates, key=overlap) if candidates else None

    def write(self):
        with self.lock:
            if self.pending:
                self.finalise()
            if rospy.get_rostime().is_zero() and not self.health.aborted:   # ended before the deadline did
                self.abort(0.0, self.simulator_never_started(time.time() - self.wall0, ended=True))
            records = list(self.records)
            if len(records) < self.interactions:
                self.problem(self.health.ended_early(rospy.Time.now().to_sec(), len(records), self.interactions))
            health = self.health.summary()
            self.updater.force_update()   # how the run ended, before the node goes
        path = write_report(self.folder, records, self.expected, self.parameters, health)
        s = summarise(records, self.expected)
        print(f'[experiment] {s["interactions"]} interactions, mapping learnt from interaction '
              f'{s["first_stable_full_mapping"] or "never"}, rows right {s["rows_correct_final"]:.2f}, '
              f'greens {s["green_rate"]:.2f}, problems {len(health["problems"]) or "none"}'
              f'{" (run aborted)" if health["aborted"] else ""}', flush=True)
        print(f'[experiment] report: {os.path.abspath(path)}', flush=True)
        return path
