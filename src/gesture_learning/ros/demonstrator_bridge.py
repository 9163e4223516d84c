"""The demonstrator node's ROS side: shows gestures through ExecutePrimitive, watches the learner's reaction
through its own recogniser (or an oracle), sets its LEDs through SetLeds, and publishes an Interaction per round.

The logic (states, judging, perception modes) is gesture_learning.experiment.demonstrator; this file only waits
for messages, calls services and actions, and publishes."""
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

from gesture_learning.experiment.demonstrator import Demonstrator, ExperimentConfigError, read_states
from gesture_learning.experiment.startup import StartupTimeout, wait_for_first
from gesture_learning.msg import (ConfidenceTable, ExecutePrimitiveAction, ExecutePrimitiveGoal, FeatureGraph, FeedbackLight,
                                  GestureClassification, Interaction, PrimitiveEvent)
from gesture_learning.srv import SetLeds, SetLedsRequest


class DemonstratorBridge:
    def __init__(self):
        p = rospy.get_param('~')
        exp = p.get('experiment', {}) or {}
        try:
            self.states = read_states(p.get('gesture_set_spec', {}), f"gesture set parameters {rospy.resolve_name('~gesture_set_spec')}")
            self.demonstrator = Demonstrator(self.states, int(exp.get('seed', 1)),
                                             str(exp.get('reaction_perception', 'vision')))
        except ExperimentConfigError as e:
            rospy.logfatal(f'demonstrator: {e} (parameters under {rospy.resolve_name("~")})')
            raise SystemExit(2)
        self.seed = int(exp.get('seed', 1))
        self.interactions = int(exp.get('interactions', 20))
        self.feedback_duration = float(exp.get('feedback_duration', 2.0))
        self.timeout = float(exp.get('gesture_timeout', 15.0))
        self.pause = float(exp.get('pause_between', 1.0))
        self.start_settle = float(exp.get('start_settle', 2.0))
        self.startup_retry = float(exp.get('startup_retry_s', 5.0))
        self.startup_timeout = float(exp.get('startup_timeout_s', 120.0))
        self.learner_robot = str(p.get('learner_robot', 'learner'))
        self.ready_topic = str(p.get('learner_ready_topic', '/learner/confidence_table'))
        # Both robots' perception must be up too: until a nodelet registers as a consumer of the camera images the
        # simulator does not wait for it (lockstep), and simulated time runs away: on a loaded machine four
        # gestures were shown, and their reactions timed out, in one wall second before anyone looked.
        self.perception_topics = list(p.get('perception_ready_topics', [f'/{self.learner_robot}/features', 'features']))
        self.cv = threading.Condition()
        self.classifications = []   # the demonstrator's own recognitions of the learner's reactions
        self.learner_events = []    # ground truth, used only by the oracle / noisy modes
        rospy.Subscriber('gesture', GestureClassification, self.on_classification, queue_size=10)
        rospy.Subscriber(p.get('events_topic', '/primitive_events'), PrimitiveEvent, self.on_event, queue_size=50)
        self.interaction_pub = rospy.Publisher('/experiment/interaction', Interaction, queue_size=10, latch=True)
        self.client = actionlib.SimpleActionClient('execute_primitive', ExecutePrimitiveAction)
        self.set_leds = rospy.ServiceProxy('set_leds', SetLeds)

    def on_classification(self, msg):
        with self.cv:
            self.classifications.append(msg)
            self.cv.notify_all()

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

    def perceive_reaction(self, after):
        """The learner's reaction as this robot perceives it: (name or None, confidence)."""
        if self.demonstrator.mode == 'vision':
            seen = self.wait_for(lambda: next((c for c in self.classifications if c.valid and
                                               c.segment.start > after), None), self.timeout)
            return (seen.label, seen.confidence) if seen else (None, 0.0)
        ended = self.wait_for(lambda: next((e for e in self.learner_events if e.phase == PrimitiveEvent.ENDED and
                                            e.header.stamp > after), None), self.timeout)
        if ended is None:
            return None, 0.0
        return self.demonstrator.perceived_reaction(ended.primitive, None), 1.0

    def run(self):
        rospy.loginfo('demonstrator: waiting for the simulator (execute_primitive, set_leds)')
        self.client.wait_for_server()
        self.set_leds.wait_for_service()
        # Start the run only once the learner is up (it latches its table at start); otherwise the first
        # gestures are shown to nobody while its node is still starting.
        waits = ([('the learner', self.ready_topic, ConfidenceTable)] if self.ready_topic else []) + \
            [('perception', topic, FeatureGraph) for topic in self.perception_topics]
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
                return
        # A perception stage that has just come up is still learning its background (motion/warmup_s): a gesture
        # shown then is partly learnt as background. Five of ten runs misrecognised their first gesture.
        rospy.loginfo(f'demonstrator: perception is up; {self.start_settle:.1f} s for it to learn the background')
        rospy.sleep(self.start_settle)
        for index in range(1, self.interactions + 1):
            if rospy.is_shutdown():
                return
            state = self.demonstrator.next_state()
            goal = ExecutePrimitiveGoal(name=state.gesture, seed=self.seed * 100003 + index, perturb=True)
            self.client.send_goal(goal)
            if not self.client.wait_for_result(rospy.Duration(self.timeout * 2)) or \
                    self.client.get_state() != GoalStatus.SUCCEEDED:
                rospy.logerr(f'demonstrator: gesture {state.gesture} did not finish ({self.client.get_goal_status_text()})')
                continue
            result = self.client.get_result()
            with self.cv:  # only reactions after this gesture count
                self.classifications = [c for c in self.classifications if c.segment.start > result.end]
                self.learner_events = [e for e in self.learner_events if e.header.stamp > result.end]
            seen, confidence = self.perceive_reaction(result.end)
            right = self.demonstrator.is_right(state, seen)
            colour = FeedbackLight.GREEN if right else FeedbackLight.RED
            try:
                self.set_leds(SetLedsRequest(colour=colour, duration=rospy.Duration(self.feedback_duration)))
            except rospy.ServiceException as e:
                rospy.logerr(f'demonstrator: set_leds failed: {e}')
            msg = Interaction(index=index, state=state.name, gesture=state.gesture, gesture_start=result.start,
                              gesture_end=result.end, reaction_seen=seen or '', reaction_confidence=confidence,
                              right=right, light=colour)
            msg.header.stamp = rospy.Time.now()
            self.interaction_pub.publish(msg)
            rospy.loginfo(f'demonstrator: #{index} {state.name}: showed {state.gesture}, saw {seen or "no reaction"} '
                          f'-> {"GREEN" if right else "RED"}')
            rospy.sleep(self.feedback_duration + self.pause)
        rospy.loginfo('demonstrator: all interactions done')
