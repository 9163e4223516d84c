"""The learner node's ROS side: messages in, LearnerSession calls, reactions out through actionlib.

One interaction: a GestureClassification arrives -> the session chooses a reaction -> it is executed through
the ExecutePrimitive action, node/reaction_latency after the segment's decision stamp -> the first red or green
light that comes on after the reaction started (and is seen after the reaction has ended) is the feedback -> the
session updates and saves its state -> the ConfidenceTable and the rviz markers are published (again when the
light goes off). Classifications of segments decided while an interaction is open are ignored (the demonstrator
waits for the learner too). An interaction without light within feedback_timeout is dropped, not guessed. Every
time is simulated and every judgement follows the stamps' order (see "interaction" below).

Live tuning: a dynamic_reconfigure server at ~tuning (LearnerTuning.cfg, made from LEARNING's live settings)
changes the exploration settings and confidence thresholds between two interactions (LearnerSession.retune).
"""
import threading
import time

import actionlib
import rospy
from dynamic_reconfigure.server import Server as ReconfigureServer
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from gesture_learning import tuning
from gesture_learning.cfg import LearnerTuningConfig
from gesture_learning.learning.segment_gate import SegmentGate
from gesture_learning.learning.settings import LEARNING
from gesture_learning.learning.session import ConfigError, LearnerSession
from gesture_learning.msg import (ConfidenceTable, ExecutePrimitiveAction, ExecutePrimitiveGoal, FeedbackLight,
                                  GestureClassification)
from gesture_learning.ros.decisions import Decisions, segment_key

IDLE, EXECUTING, AWAITING_LIGHT = 'idle', 'executing', 'awaiting_light'


def _colour(r, g, b, a=1.0):
    return ColorRGBA(r=r, g=g, b=b, a=a)


def value_colour(v, lo, hi):
    """Red (lowest) through yellow to green (highest) for the table grid."""
    x = 0.5 if hi - lo < 1e-12 else (v - lo) / (hi - lo)
    return _colour(min(1.0, 2 * (1 - x)), min(1.0, 2 * x), 0.1, 0.9)


class LearnerBridge:
    def __init__(self):
        cfg = rospy.get_param('~')
        source = f'ROS parameters under {rospy.resolve_name("~")}'
        try:
            # every setting checked before anything starts: a bad value is a named error, not a traceback later
            self.session = LearnerSession(cfg, source)
            self.opt = self.session.settings['node']
        except ConfigError as e:
            rospy.logfatal(str(e))
            raise SystemExit(2)
        self.lock = threading.Lock()
        self.cv = threading.Condition(self.lock)
        self.state = IDLE
        self.busy_until = None       # simulated end of the last interaction: gestures before it were seen busy
        self.light_until = None      # stamp of the last light handled
        self.executions = 0
        self.result_key = None
        self.goal_start = None
        self.reaction_end = None
        # segments that began during its own motion or the other robot's light show no gesture
        self.gate = SegmentGate(self.opt['ego_motion_settle'], self.opt['light_settle'])
        self.light_onset = None      # stamp at which the currently lit colour came on
        self.light_colour = FeedbackLight.OFF
        resumed = self.session.resume()
        for m in self.session.messages:
            (rospy.logerr if m in self.session.problems else rospy.loginfo)(f'learner: {m}')
        self.table_pub = rospy.Publisher(self.opt['table_topic'], ConfidenceTable, queue_size=1, latch=True)
        self.marker_pub = rospy.Publisher(self.opt['marker_topic'], MarkerArray, queue_size=1, latch=True)
        self.client = actionlib.SimpleActionClient(self.opt['action'], ExecutePrimitiveAction)
        self.decisions = Decisions('learner', self.opt['decide_service'])
        self.gesture_topic = rospy.resolve_name(self.opt['gesture_topic'])
        # unbounded queues: every gesture owes an answer, and every light counts (its stamps drive the timeouts)
        rospy.Subscriber(self.gesture_topic, GestureClassification, self.on_gesture, queue_size=None)
        rospy.Subscriber(self.opt['light_topic'], FeedbackLight, self.on_light, queue_size=None)
        self.live = tuning.declarations(LEARNING)
        self.tuning_started = False
        self.reconfigure = ReconfigureServer(LearnerTuningConfig, self.on_tuning,
                                             namespace='~' + tuning.TUNING_NAMESPACE)
        self.publish()   # latched: the demonstrator starts once it has it (and this node listens)
        rospy.loginfo(f'learner: {self.session.kind} over {len(self.session.gestures)} gestures x '
                      f'{len(self.session.reactions)} reactions, state {self.session.store.path} '
                      f'({"resumed" if resumed else "fresh"})')

    # -- interaction -------------------------------------------------------------------------------------
    # Everything below acts on simulated stamps in their order, never on when a message happens to arrive: a
    # classification is judged at its segment's decision stamp, once the lights up to that stamp are in; the
    # reaction starts node/reaction_latency after that stamp; the segment's decision is answered only when the
    # simulator has the goal, and the reaction's end is a decision too (answered once this node knows it), so the
    # simulator never runs past a time this node still had to act at (docs/SIMULATOR.md, "Decisions").
    def on_gesture(self, msg):
        key = segment_key(msg.segment)
        goal = None
        try:
            goal = self.judge(msg, key)
        finally:
            if goal is None:   # no reaction: answered here; a reaction's goal answers it as it arrives
                self.decisions.decide(answered=[key])
        if goal is not None:   # outside the lock: on_done takes it
            self.client.send_goal(goal, done_cb=self.on_done)

    def judge(self, msg, key):
        """The reaction's goal (answering decision `key`), or None when the gesture gets none."""
        # a classification without segment times (not from a perception stage: a tool, a test) is judged as it
        # arrives, with nothing to put it in order with
        timed = not msg.segment.header.stamp.is_zero()
        stamp = msg.segment.header.stamp if timed else rospy.Time.now()
        with self.cv:
            # the other robot's light up to this stamp decides whether an interaction is still open and what the
            # gate says; lights come every frame, so the wait is short (bounded: a light topic that never came)
            deadline = time.monotonic() + self.opt['decision_wait_s']
            while timed and (self.light_until is None or self.light_until < stamp) and not rospy.is_shutdown():
                if time.monotonic() > deadline:
                    rospy.logwarn(f'learner: no light up to t={stamp.to_sec():.3f} s after '
                                  f'{self.opt["decision_wait_s"]:.0f} s (wall); judging the gesture without it')
                    break
                self.cv.wait(0.05)
            if not msg.valid:
                rospy.logwarn_throttle(10, f'learner: ignoring an invalid classification ({msg.error})')
                return
            if msg.confidence < self.opt['min_classification_confidence']:
                rospy.loginfo_throttle(10, f'learner: ignoring {msg.label!r} at confidence {msg.confidence:.2f}')
                return
            if self.state != IDLE or (self.busy_until is not None and stamp < self.busy_until):
                rospy.loginfo_throttle(5, f'learner: busy ({self.state}); ignoring gesture {msg.label!r}')
                return
            # Ego-motion (its reaction moves its camera, arms may enter the view) and the other robot's LEDs
            # switching (background subtraction reads that as motion) make segments that show no gesture.
            admitted, why = self.gate.admits(None if msg.segment.start.is_zero() else msg.segment.start.to_sec(),
                                             stamp.to_sec())
            if not admitted:
                rospy.loginfo(f'learner: ignoring {msg.label!r}: {why}')
                return
            try:
                reaction = self.session.react(msg.label, msg.class_names, msg.probabilities)
            except KeyError as e:
                rospy.logwarn_throttle(10, f'learner: {e.args[0]} (topic {self.gesture_topic})')
                return
            if not self.client.wait_for_server(rospy.Duration(5.0)):
                rospy.logerr_throttle(10, 'learner: no ExecutePrimitive action server; interaction dropped')
                self.session.cancel()
                return
            self.state = EXECUTING
            self.goal_start = stamp + rospy.Duration(self.opt['reaction_latency'])
            self.reaction_end = None
            self.executions += 1
            self.result_key = f'{rospy.get_name()}/reaction/{self.executions}/end'
            rospy.loginfo(f'learner: saw {msg.label!r} -> reacting with {reaction!r} at t={self.goal_start.to_sec():.3f} s')
            # the perturbation seed follows the update count, so it keeps counting after a restart
            seed = (self.session.seed * 100003 + self.session.learner.updates + 1) % 2 ** 32   # the goal's uint32
            return ExecutePrimitiveGoal(name=reaction, seed=seed, perturb=self.opt['perturb'],
                                        start_at=self.goal_start, result_decision=self.result_key, answers=[key])

    def close(self, stamp):
        """The open interaction ends at `stamp` (simulated): gestures from then on are judged again. Lock held."""
        self.state = IDLE
        self.busy_until = stamp

    def on_done(self, status, result):
        with self.lock:
            key = self.result_key
            if self.state == EXECUTING:
                if status == GoalStatus.SUCCEEDED and result is not None and result.success:
                    self.gate.own_motion_ended(result.end.to_sec())
                    self.state = AWAITING_LIGHT
                    self.reaction_end = result.end
                else:
                    why = result.message if result is not None else f'goal status {status}'
                    rospy.logwarn(f'learner: reaction failed ({why}); interaction dropped')
                    self.session.cancel()
                    self.close(result.end if result is not None and not result.end.is_zero() else rospy.Time.now())
        # the end of the reaction is known here: the simulator may step on
        self.decisions.decide(answered=[key])

    def on_light(self, msg):
        stamp = msg.header.stamp if not msg.header.stamp.is_zero() else rospy.Time.now()
        lit = msg.colour in (FeedbackLight.RED, FeedbackLight.GREEN) and \
            msg.confidence >= self.opt['min_light_confidence']
        colour = msg.colour if lit else FeedbackLight.OFF
        with self.cv:
            self.gate.light(lit, stamp.to_sec())
            went_off = False
            if colour != self.light_colour:
                went_off = colour == FeedbackLight.OFF
                self.light_colour = colour
                self.light_onset = stamp if lit else None
            self.light_until = stamp
            self.cv.notify_all()
            self.advance(stamp, lit, colour)
            # the table as it stands when the light goes off: what the monitor records for the interaction
            if went_off:
                self.publish(stamp, ConfidenceTable.LIGHT_OFF)

    def advance(self, stamp, lit, colour):
        """The open interaction at the light seen at `stamp`: feedback, or a timeout. Lock held."""
        if self.state == EXECUTING and (stamp - self.goal_start).to_sec() > self.opt['action_timeout']:
            rospy.logwarn('learner: reaction timed out; cancelling it, interaction dropped')
            self.client.cancel_goal()
            self.session.cancel()
            self.close(stamp)
            return
        if self.state != AWAITING_LIGHT or stamp <= self.reaction_end:
            return
        if (stamp - self.reaction_end).to_sec() > self.opt['feedback_timeout']:
            rospy.logwarn('learner: no feedback light in time; interaction dropped')
            self.session.cancel()
            self.close(self.reaction_end + rospy.Duration(self.opt['feedback_timeout']))
            return
        # a light that was already on before the reaction started belongs to an earlier interaction
        if not lit or self.light_onset is None or self.light_onset < self.goal_start:
            return
        green = colour == FeedbackLight.GREEN
        try:
            self.session.feedback(green)
        except OSError as e:   # StateSaveError names the path and says the state is kept in memory
            rospy.logerr(f'learner: {e}')
        self.close(stamp)
        rospy.loginfo(f'learner: {"green" if green else "red"} light -> update {self.session.learner.updates}')
        self.publish(stamp, ConfidenceTable.UPDATED)

    def on_tuning(self, config, _level):
        """dynamic_reconfigure: the server's first call carries the generated defaults and is answered with the
        values in force (config files, parameters); later calls change live settings. Answers with what is in force
        (a refused change is logged and undone)."""
        with self.cv:
            if self.tuning_started:
                changes = tuning.changes(self.live, config, self.session.settings)
                try:
                    self.session.retune(changes, f'dynamic_reconfigure of {rospy.resolve_name("~tuning")}')
                    if changes:
                        rospy.loginfo(f'learner: retuned {changes}')
                except ConfigError as e:
                    rospy.logerr(f'learner: tuning refused: {e}')
            self.tuning_started = True
            for name, value in tuning.config_of(self.live, self.session.settings).items():
                config[name] = value
        return config

    # -- output ------------------------------------------------------------------------------------------
    def publish(self, stamp=None, event=ConfidenceTable.STARTED):
        """The table, stamped with the simulated time of the light it follows (start: the clock)."""
        values, best, updates = self.session.table()
        msg = ConfidenceTable(event=event)
        msg.header.stamp = stamp if stamp is not None else rospy.Time.now()
        msg.learner = self.session.kind
        msg.gestures, msg.reactions = self.session.gestures, self.session.reactions
        msg.values = [float(v) for v in values.ravel()]
        msg.best = [int(b) for b in best]
        msg.updates = int(updates)
        self.table_pub.publish(msg)
        self.marker_pub.publish(self.markers(values, best))

    def markers(self, values, best):
        frame, stamp = self.opt['marker_frame'], rospy.Time.now()
        ox, oy, oz = self.opt['table_origin']
        s = self.opt['cell_size']
        lo, hi = float(values.min()), float(values.max())
        if lo >= 0.0 and hi <= 1.0:   # probabilities: keep their absolute meaning
            lo, hi = 0.0, 1.0
        out = MarkerArray()

        def marker(ns, mid, mtype):
            m = Marker()
            m.header.frame_id, m.header.stamp = frame, stamp
            m.ns, m.id, m.type, m.action = ns, mid, mtype, Marker.ADD
            m.pose.orientation.w = 1.0
            return m
        K, R = values.shape
        for g in range(K):
            for r in range(R):
                m = marker('confidence_table', g * R + r, Marker.CUBE)
                m.pose.position = Point(x=ox, y=oy + r * s, z=oz - g * s)
                edge = 0.9 * s if best[g] == r else 0.7 * s   # the chosen reaction's cell is drawn larger
                m.scale.x, m.scale.y, m.scale.z = 0.02, edge, edge
                m.color = value_colour(float(values[g, r]), lo, hi)
                out.markers.append(m)
        for g, name in enumerate(self.session.gestures):
            m = marker('confidence_table_labels', g, Marker.TEXT_VIEW_FACING)
            m.pose.position = Point(x=ox, y=oy - s, z=oz - g * s)
            m.scale.z, m.color, m.text = 0.4 * s, _colour(1, 1, 1), name
            out.markers.append(m)
        for r, name in enumerate(self.session.reactions):
            m = marker('confidence_table_labels', K + r, Marker.TEXT_VIEW_FACING)
            m.pose.position = Point(x=ox, y=oy + r * s, z=oz + s * (1.0 + 0.6 * (r % 2)))  # staggered: no overlap
            m.scale.z, m.color, m.text = 0.4 * s, _colour(1, 1, 1), name
            out.markers.append(m)
        m = marker('feedback_light', 0, Marker.SPHERE)
        m.pose.position = Point(*self.opt['light_position'])
        m.scale.x = m.scale.y = m.scale.z = 0.15
        last = self.session.last_feedback
        m.color = _colour(0.5, 0.5, 0.5, 0.5) if last is None else (_colour(0, 1, 0) if last else _colour(1, 0, 0))
        out.markers.append(m)
        return out


def main():
    rospy.init_node('learner')
    LearnerBridge()
    rospy.spin()
