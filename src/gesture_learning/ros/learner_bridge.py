"""The learner node's ROS side: messages in, LearnerSession calls, reactions out through actionlib.

One interaction: a GestureClassification arrives -> the session chooses a reaction -> it is executed through
the ExecutePrimitive action -> the first red or green light that comes on after the reaction started (and is
seen once the reaction has ended) is the feedback -> the session updates and saves its state -> the
ConfidenceTable and the rviz markers are published. Classifications that arrive while an interaction is open
are ignored (the demonstrator waits for the learner too). An interaction without light within
feedback_timeout is dropped, not guessed.
"""
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from gesture_learning.learning.segment_gate import SegmentGate
from gesture_learning.learning.session import ConfigError, LearnerSession
from gesture_learning.msg import (ConfidenceTable, ExecutePrimitiveAction, ExecutePrimitiveGoal, FeedbackLight,
                                  GestureClassification)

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
        self.state = IDLE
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
        self.publish()
        self.gesture_topic = rospy.resolve_name(self.opt['gesture_topic'])
        rospy.Subscriber(self.gesture_topic, GestureClassification, self.on_gesture, queue_size=5)
        rospy.Subscriber(self.opt['light_topic'], FeedbackLight, self.on_light, queue_size=30)
        self.timer = rospy.Timer(rospy.Duration(0.25), self.on_timer)
        rospy.loginfo(f'learner: {self.session.kind} over {len(self.session.gestures)} gestures x '
                      f'{len(self.session.reactions)} reactions, state {self.session.store.path} '
                      f'({"resumed" if resumed else "fresh"})')

    # -- interaction -------------------------------------------------------------------------------------
    def on_gesture(self, msg):
        if not msg.valid:
            rospy.logwarn_throttle(10, f'learner: ignoring an invalid classification ({msg.error})')
            return
        if msg.confidence < self.opt['min_classification_confidence']:
            rospy.loginfo_throttle(10, f'learner: ignoring {msg.label!r} at confidence {msg.confidence:.2f}')
            return
        with self.lock:
            if self.state != IDLE:
                rospy.loginfo_throttle(5, f'learner: busy ({self.state}); ignoring gesture {msg.label!r}')
                return
            # Ego-motion (its reaction moves its camera, arms may enter the view) and the other robot's LEDs
            # switching (background subtraction reads that as motion) make segments that show no gesture.
            admitted, why = self.gate.admits(None if msg.segment.start.is_zero() else msg.segment.start.to_sec())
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
            self.goal_start = rospy.Time.now()
            rospy.loginfo(f'learner: saw {msg.label!r} -> reacting with {reaction!r}')
            # the perturbation seed follows the update count, so it keeps counting after a restart
            seed = (self.session.seed * 100003 + self.session.learner.updates + 1) % 2 ** 32   # the goal's uint32
            goal = ExecutePrimitiveGoal(name=reaction, seed=seed, perturb=self.opt['perturb'])
            self.client.send_goal(goal, done_cb=self.on_done)

    def on_done(self, status, result):
        with self.lock:
            if self.state != EXECUTING:
                return
            self.gate.own_motion_ended(rospy.Time.now().to_sec())
            if status == GoalStatus.SUCCEEDED and result is not None and result.success:
                self.state = AWAITING_LIGHT
                self.reaction_end = rospy.Time.now()
            else:
                why = result.message if result is not None else f'goal status {status}'
                rospy.logwarn(f'learner: reaction failed ({why}); interaction dropped')
                self.session.cancel()
                self.state = IDLE

    def on_light(self, msg):
        stamp = msg.header.stamp if not msg.header.stamp.is_zero() else rospy.Time.now()
        lit = msg.colour in (FeedbackLight.RED, FeedbackLight.GREEN) and \
            msg.confidence >= self.opt['min_light_confidence']
        colour = msg.colour if lit else FeedbackLight.OFF
        with self.lock:
            self.gate.light(lit, stamp.to_sec())
            if colour != self.light_colour:
                self.light_colour = colour
                self.light_onset = stamp if lit else None
            if not lit or self.state != AWAITING_LIGHT:
                return
            # a light that was already on before the reaction started belongs to an earlier interaction
            if self.light_onset is None or self.light_onset < self.goal_start:
                return
            green = colour == FeedbackLight.GREEN
            try:
                self.session.feedback(green)
            except OSError as e:   # StateSaveError names the path and says the state is kept in memory
                rospy.logerr(f'learner: {e}')
            self.state = IDLE
            rospy.loginfo(f'learner: {"green" if green else "red"} light -> update {self.session.learner.updates}')
            self.publish()

    def on_timer(self, _event):
        now = rospy.Time.now()
        with self.lock:
            if self.state == EXECUTING and (now - self.goal_start).to_sec() > self.opt['action_timeout']:
                rospy.logwarn('learner: reaction timed out; cancelling it, interaction dropped')
                self.client.cancel_goal()
                self.session.cancel()
                self.state = IDLE
            elif self.state == AWAITING_LIGHT and (now - self.reaction_end).to_sec() > self.opt['feedback_timeout']:
                rospy.logwarn('learner: no feedback light in time; interaction dropped')
                self.session.cancel()
                self.state = IDLE

    # -- output ------------------------------------------------------------------------------------------
    def publish(self):
        values, best, updates = self.session.table()
        msg = ConfidenceTable()
        msg.header.stamp = rospy.Time.now()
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
