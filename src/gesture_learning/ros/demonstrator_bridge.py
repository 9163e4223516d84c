"""The demonstrator node's ROS side: shows gestures through ExecutePrimitive, watches the learner's reaction
through its own recogniser (or an oracle), sets its LEDs through SetLeds, and publishes an Interaction per round.

The logic (states, judging, perception modes) is gesture_learning.experiment.demonstrator; this file only waits
for messages, calls services and actions, and publishes. It also refuses a run that cannot work before it starts:
a simulator that does not come up within experiment/simulator_timeout_s, a primitives file without the gesture
set's gestures and reactions or with one longer than an interaction; and it cancels a gesture that runs past its
deadline (expected duration + experiment/primitive_overrun_s). The experiment monitor reports each in the run's
report (it checks the same things: see experiment_monitor.py)."""
import threading
import time

import actionlib
import rospy
import yaml
from actionlib_msgs.msg import GoalStatus

from gesture_learning.experiment.demonstrator import Demonstrator, ExperimentConfigError, read_states
from gesture_learning.experiment.startup import StartupTimeout, wait_for_first
from gesture_learning.msg import (ConfidenceTable, ExecutePrimitiveAction, ExecutePrimitiveGoal, FeatureGraph, FeedbackLight,
                                  GestureClassification, Interaction, PrimitiveEvent)
from gesture_learning.srv import SetLeds, SetLedsRequest
from gesture_learning.ros.decisions import START, Decisions, segment_key
from gesture_learning import yaml_text
from gesture_learning.experiment.settings import DEMONSTRATOR_WIRING, EXPERIMENT
from gesture_learning.settings import SettingsError


def repertoire(spec, states):
    """(gestures, reactions) a gesture set needs from the simulator: the gestures its states show, and the
    reactions the learner may try (the set's 'reactions' list; without one, every state's reactions)."""
    gestures = sorted({s.gesture for s in states})
    listed = spec.get('reactions') if isinstance(spec, dict) else None
    reactions = sorted(set(listed) if isinstance(listed, list) else {r for s in states for r in s.reactions})
    return gestures, reactions


def read_primitives(path):
    """The primitives file as {name: expected duration in simulated s}: what the simulator takes from start to rest,
    (last waypoint t + return (default 1 s)) x time_scale. Numbers go through float(): the simulator's YAML reader
    takes 1e9 as a number, PyYAML as a string. Raises OSError, yaml.YAMLError, or ValueError naming the field."""
    with open(path) as f:
        doc = yaml_text.load(f)
    primitives = doc.get('primitives') if isinstance(doc, dict) else None
    if not isinstance(primitives, dict):
        raise ValueError("needs a mapping 'primitives'")
    try:
        scale = float(doc.get('time_scale', 1.0))
    except (TypeError, ValueError):
        raise ValueError(f'time_scale {doc.get("time_scale")!r} is not a number') from None
    out = {}
    for name, spec in primitives.items():
        try:
            peak = max(float(w['t']) for track in spec['tracks'] for w in track['waypoints'])
            out[name] = (peak + float(spec.get('return', 1.0))) * scale
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ValueError(f'primitive {name!r}: cannot read its waypoint times ({e!r})') from None
    return out


def check_primitives(path, gestures, reactions, longest_s, longest_name='gesture_timeout'):
    """'' if the primitives file `path` has every gesture and reaction, none taking longer than longest_s
    (simulated s, from start to rest: last waypoint + return; the setting longest_name); else what is wrong, in one
    line. The simulator
    refuses a goal for a primitive it does not have, so without this check a run whose file lacks the reactions
    refuses every reaction and still reports 'problems: none'."""
    try:
        durations = read_primitives(path)
    except (OSError, yaml.YAMLError, ValueError) as e:
        return f'primitives file {path}: cannot read its primitives ({e})'
    wrong = []
    for role, names in (('gesture', gestures), ('reaction', reactions)):
        missing = [n for n in names if n not in durations]
        if missing:
            wrong.append(f'has no {role} {", ".join(missing)} (the simulator refuses every goal for it)')
        for name in names:
            if name not in missing and durations[name] > longest_s:
                wrong.append(f'{role} {name} takes {durations[name]:g} s (simulated), longer than {longest_name} '
                             f'({longest_s:g} s): the robot would stay busy for that long')
    return f'primitives file {path} ' + '; '.join(wrong) if wrong else ''


class PrimitiveDeadlines:
    """How long a primitive may run: its expected duration (what the simulator takes: last waypoint + return,
    times time_scale, as the file read at start says) plus overrun_s (simulated s)."""

    def __init__(self, path, overrun_s):
        self.path, self.overrun_s = path, float(overrun_s)
        try:
            self._expected = read_primitives(path)
        except (OSError, yaml.YAMLError, ValueError):
            self._expected = {}   # reported by check_primitives; nothing is timed then

    def expected_s(self, name):
        """Expected duration (simulated s), None for a primitive the file does not have (or cannot be read)."""
        return self._expected.get(name)

    def deadline_s(self, name):
        expected = self.expected_s(name)
        return None if expected is None else expected + self.overrun_s


def wait_for_action_server(client, timeout_s):
    """SimpleActionClient.wait_for_server with a deadline in wall seconds. Its own timeout is in ROS time, and
    on simulated time without a simulator the clock stands at 0, so that wait never ends. True once connected."""
    connected = threading.Event()

    def wait():
        if client.wait_for_server():
            connected.set()
    threading.Thread(target=wait, daemon=True).start()
    deadline = time.monotonic() + timeout_s
    while not connected.is_set() and not rospy.is_shutdown() and time.monotonic() < deadline:
        connected.wait(0.1)
    return connected.is_set()


class DemonstratorBridge:
    def __init__(self):
        p = rospy.get_param('~')
        try:
            cfg = EXPERIMENT.read(p, f'ROS parameters under {rospy.resolve_name("~")}', ignore=DEMONSTRATOR_WIRING)
            exp = cfg['experiment']
            self.states = read_states(p.get('gesture_set_spec', {}), f"gesture set parameters {rospy.resolve_name('~gesture_set_spec')}")
            self.demonstrator = Demonstrator(self.states, exp['seed'], exp['reaction_perception'])
        except (SettingsError, ExperimentConfigError) as e:
            rospy.logfatal(f'demonstrator: {e} (parameters under {rospy.resolve_name("~")})')
            raise SystemExit(2)
        self.seed = exp['seed']
        self.interactions = exp['interactions']
        self.feedback_duration = exp['feedback_duration']
        self.timeout = exp['gesture_timeout']
        self.pause = exp['pause_between']
        self.start_settle = exp['start_settle']
        self.feedback_latency = exp['feedback_latency']
        self.startup_retry = exp['startup_retry_s']
        self.startup_timeout = exp['startup_timeout_s']
        self.simulator_timeout = exp['simulator_timeout_s']
        overrun = exp['primitive_overrun_s']
        # the file the simulator runs (experiment.launch passes the same one to both)
        self.primitives_file = str(p.get('primitives_file', ''))
        self.repertoire = repertoire(p.get('gesture_set_spec', {}), self.states)
        self.deadlines = PrimitiveDeadlines(self.primitives_file, overrun) if self.primitives_file else None
        self.learner_robot = str(p.get('learner_robot', 'learner'))
        self.ready_topic = str(p.get('learner_ready_topic', '/learner/confidence_table'))
        # Both robots' perception must be up too: until a nodelet registers as a consumer of the camera images the
        # simulator does not wait for it (lockstep), and simulated time runs away: on a loaded machine four
        # gestures were shown, and their reactions timed out, in one wall second before anyone looked.
        self.perception_topics = list(p.get('perception_ready_topics', [f'/{self.learner_robot}/features', 'features']))
        self.cv = threading.Condition()
        self.decisions = Decisions('demonstrator', exp['decide_service'], exp['pending_decisions_topic'])
        self.window = None          # (gesture end, timeout) while a reaction is awaited, simulated s
        self.seen = None            # the classification that is the reaction, until the main loop has judged it
        self.classifications = []   # the demonstrator's own recognitions of the learner's reactions
        self.learner_events = []    # ground truth, used only by the oracle / noisy modes
        rospy.Subscriber('gesture', GestureClassification, self.on_classification, queue_size=10)
        rospy.Subscriber(p.get('events_topic', '/primitive_events'), PrimitiveEvent, self.on_event, queue_size=50)
        self.interaction_pub = rospy.Publisher('/experiment/interaction', Interaction, queue_size=10, latch=True)
        self.client = actionlib.SimpleActionClient('execute_primitive', ExecutePrimitiveAction)
        self.set_leds = rospy.ServiceProxy('set_leds', SetLeds)

    def on_classification(self, msg):
        """Each finished segment of the learner owes a decision: the first valid one that began after the gesture
        ended and whose light would come before the timeout is the reaction (answered with the light and the next
        gesture, in run()); every other one is answered at once."""
        with self.cv:
            self.classifications.append(msg)
            w = self.window
            if (w is not None and self.seen is None and msg.valid and msg.segment.start.to_sec() > w[0] and
                    msg.segment.header.stamp.to_sec() + self.feedback_latency <= w[1]):
                self.seen = msg
                self.cv.notify_all()
                return
            self.cv.notify_all()
        self.decisions.decide(answered=[segment_key(msg.segment)])

    def on_event(self, msg):
        if msg.robot == self.learner_robot:
            with self.cv:
                self.learner_events.append(msg)
                self.cv.notify_all()

    def wait_for(self, predicate, timeout):
        """Waits (simulated time) until predicate() returns something; returns it or None."""
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        with self.cv:
            while not rospy.is_shutdown():
                found = predicate()
                if found is not None:
                    return found
                if rospy.Time.now() > deadline:
                    return None
                self.cv.wait(0.05)
        return None

    def wait_ready(self, waits):
        """Waits for the first message on each (who, topic, type); False when shut down meanwhile (exit 1 on a
        start-up timeout)."""
        for who, topic, msg_type in waits:
            name = rospy.resolve_name(topic)
            rospy.loginfo(f'demonstrator: waiting for {who} ({name})')
            try:
                first = wait_for_first(
                    lambda callback: rospy.Subscriber(name, msg_type, callback, queue_size=1).unregister,
                    f'{who} ({name})', self.startup_retry, self.startup_timeout,
                    warn=lambda text: rospy.logwarn(f'demonstrator: {text}'), is_shutdown=rospy.is_shutdown)
            except StartupTimeout as e:
                rospy.logfatal(f'demonstrator: {e}; giving up')
                raise SystemExit(1)
            if first is None:  # shut down while waiting
                return False
        return True

    def perceive_reaction(self, after, timeout_key, timeout_at, holding):
        """The learner's reaction as this robot perceives it: (name or None, confidence, light time, decisions
        owed). Vision: the reaction is the classification on_classification kept; none came when the simulator
        waits for the timeout decision and for no other decision due by then (each would be answered first),
        so what counts does not depend on when the messages arrived. The light comes feedback_latency after the
        reaction's segment was decided, or at the timeout."""
        def timed_out():
            p = self.decisions.pending
            if not holding:
                return rospy.Time.now().to_sec() >= timeout_at
            return p is not None and timeout_key in p.keys and \
                not any(k != timeout_key and d.to_sec() <= timeout_at for k, d in zip(p.keys, p.due))
        if self.demonstrator.mode == 'vision':
            while not rospy.is_shutdown():
                with self.cv:
                    if self.seen is not None:
                        seen, self.seen, self.window = self.seen, None, None
                        return (seen.label, seen.confidence,
                                seen.segment.header.stamp.to_sec() + self.feedback_latency,
                                [segment_key(seen.segment), timeout_key])
                    if timed_out():
                        self.window = None
                        return None, 0.0, timeout_at, [timeout_key]
                    self.cv.wait(0.05)
            return None, 0.0, timeout_at, [timeout_key]
        # oracle and noisy: the simulator's own events (not held for: repeatable only on an idle machine)
        with self.cv:
            self.window = None
        ended = self.wait_for(lambda: next((e for e in self.learner_events if e.phase == PrimitiveEvent.ENDED and
                                            e.header.stamp > after), None), self.timeout)
        if ended is None:
            return None, 0.0, timeout_at, [timeout_key]
        return (self.demonstrator.perceived_reaction(ended.primitive, None), 1.0,
                max(ended.header.stamp.to_sec() + self.feedback_latency, rospy.Time.now().to_sec()), [timeout_key])

    def give_up(self, why, code):
        """Ends this node over a run that cannot work. The experiment monitor checks the same and ends the run
        with `why` in its report; this node waits (wall time, up to simulator_timeout_s) for that shutdown first,
        so that with required nodes its own exit does not end the run before the report is written."""
        rospy.logfatal(f'demonstrator: {why}; giving up')
        deadline = time.monotonic() + self.simulator_timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            time.sleep(0.1)
        raise SystemExit(code)

    def run(self):
        if self.primitives_file:
            bad = check_primitives(self.primitives_file, *self.repertoire, self.timeout)
            if bad:
                self.give_up(bad, 2)
        else:
            rospy.logwarn('demonstrator: no ~primitives_file: primitives are not checked, gestures not timed')
        rospy.loginfo(f'demonstrator: waiting for the simulator (execute_primitive, set_leds; at most '
                      f'{self.simulator_timeout:.0f} s wall)')
        started = time.monotonic()
        if not wait_for_action_server(self.client, self.simulator_timeout):
            if rospy.is_shutdown():
                return
            self.give_up(f'the simulator did not start: no {rospy.resolve_name("execute_primitive")} action server '
                         f'after {self.simulator_timeout:.0f} s (wall, experiment/simulator_timeout_s)', 1)
        try:
            self.set_leds.wait_for_service(max(0.1, self.simulator_timeout - (time.monotonic() - started)))
        except rospy.ROSInterruptException:
            raise   # shut down while waiting (a ROSException too): not a simulator that failed to start
        except rospy.ROSException:
            self.give_up(f'the simulator did not start: no {rospy.resolve_name("set_leds")} service after '
                         f'{self.simulator_timeout:.0f} s (wall, experiment/simulator_timeout_s)', 1)
        # The simulator holds its clock at start_time until the decision 'start' is answered (its decision barrier,
        # docs/SIMULATOR.md): every time of the run is then counted from there, not from when start-up ended.
        start = self.decisions.wait_pending(lambda m: True, self.simulator_timeout)
        holding = start is not None and START in start.keys
        if not holding:
            rospy.logwarn('demonstrator: the simulator has no decision barrier (~hold_for_decisions false): gestures '
                          'start at times that depend on how fast the nodes run')
        # Start the run only once the learner is up (it latches its table at start); otherwise the first
        # gestures are shown to nobody while its node is still starting.
        waits = [('the learner', self.ready_topic, ConfidenceTable)] if self.ready_topic else []
        if not self.wait_ready(waits):
            return
        first_key = f'{rospy.get_name()}/gesture/1'
        if holding:
            # A perception stage that has just come up is still learning its background (motion/warmup_s): a
            # gesture shown then is partly learnt as background. Five of ten runs misrecognised their first gesture.
            start_at = start.header.stamp.to_sec() + self.start_settle
            self.decisions.decide(answered=[START], opened=[(first_key, start_at)])
        # Both robots' perception must be up too: until a nodelet registers as a consumer of the camera images the
        # simulator does not wait for it (lockstep), and simulated time runs away.
        if not self.wait_ready([('perception', topic, FeatureGraph) for topic in self.perception_topics]):
            return
        if not holding:
            rospy.loginfo(f'demonstrator: perception is up; {self.start_settle:.1f} s for it to learn the background')
            start_at = rospy.Time.now().to_sec() + self.start_settle
        owed = [first_key]      # decisions answered once the next gesture is in the simulator
        for index in range(1, self.interactions + 1):
            if rospy.is_shutdown():
                return
            state = self.demonstrator.next_state()
            end_key = f'{rospy.get_name()}/gesture/{index}/end'
            goal = ExecutePrimitiveGoal(name=state.gesture, seed=self.seed * 100003 + index, perturb=True,
                                        start_at=rospy.Time(start_at), result_decision=end_key if holding else '',
                                        answers=owed)
            # A gesture that runs past its deadline keeps the robot busy (every next goal refused): cancel it.
            deadline = self.deadlines.deadline_s(state.gesture) if self.deadlines else None
            deadline = self.timeout * 2 if deadline is None else deadline
            self.client.send_goal(goal)   # it answers the decisions owed as it reaches the simulator
            owed = []
            wait = max(0.0, start_at - rospy.Time.now().to_sec()) + deadline
            if not self.client.wait_for_result(rospy.Duration(wait)):
                self.client.cancel_goal()
                rospy.logerr(f'demonstrator: gesture {state.gesture} still running after its deadline of '
                             f'{deadline:.1f} s (simulated; expected duration + experiment/primitive_overrun_s); '
                             f'cancelled it')
                self.client.wait_for_result(rospy.Duration(self.timeout))
                start_at = rospy.Time.now().to_sec() + self.pause
                continue
            if self.client.get_state() != GoalStatus.SUCCEEDED:
                rospy.logerr(f'demonstrator: gesture {state.gesture} did not finish ({self.client.get_goal_status_text()})')
                self.decisions.decide(answered=[end_key])
                start_at = rospy.Time.now().to_sec() + self.pause
                continue
            result = self.client.get_result()
            end, timeout_at = result.end.to_sec(), result.end.to_sec() + self.timeout
            timeout_key = f'{rospy.get_name()}/gesture/{index}/timeout'
            with self.cv:  # only reactions after this gesture count
                self.classifications = [c for c in self.classifications if c.segment.start > result.end]
                self.learner_events = [e for e in self.learner_events if e.header.stamp > result.end]
                self.seen = None
                self.window = (end, timeout_at)
            # the reaction is awaited from here: the simulator may step on past the gesture's end, but not past
            # the timeout before this node has judged what came until then
            self.decisions.decide(answered=[end_key], opened=[(timeout_key, timeout_at)]
                                  if holding and self.demonstrator.mode == 'vision' else [])
            seen, confidence, light_at, owed = self.perceive_reaction(result.end, timeout_key, timeout_at, holding)
            right = self.demonstrator.is_right(state, seen)
            colour = FeedbackLight.GREEN if right else FeedbackLight.RED
            try:
                self.set_leds(SetLedsRequest(colour=colour, duration=rospy.Duration(self.feedback_duration),
                                             start_at=rospy.Time(light_at)))
            except rospy.ServiceException as e:
                rospy.logerr(f'demonstrator: set_leds failed: {e}')
            msg = Interaction(index=index, state=state.name, gesture=state.gesture, gesture_start=result.start,
                              gesture_end=result.end, reaction_seen=seen or '', reaction_confidence=confidence,
                              right=right, light=colour)
            msg.header.stamp = rospy.Time(light_at)
            self.interaction_pub.publish(msg)
            rospy.loginfo(f'demonstrator: #{index} {state.name}: showed {state.gesture}, saw {seen or "no reaction"} '
                          f'-> {"GREEN" if right else "RED"} at t={light_at:.3f} s')
            start_at = light_at + self.feedback_duration + self.pause
        # the last light is in: nothing more to decide; its time runs out as after the others
        self.decisions.decide(answered=owed)
        rospy.sleep(max(0.0, start_at - rospy.Time.now().to_sec()))
        rospy.loginfo('demonstrator: all interactions done')
        # With required nodes this node's exit ends the run: leave the monitor (wall) time to take the learner's
        # last table and end it with its report.
        deadline = time.monotonic() + self.simulator_timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            time.sleep(0.1)
