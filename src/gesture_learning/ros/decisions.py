"""The Python side of the simulator's decision barrier (docs/SIMULATOR.md, "Decisions"; the C++ side is
common/decision_barrier.h). A node that acts on what it observed sends its commands with a start_at derived from
simulated stamps only; a goal answers the decisions it stands for itself (ExecutePrimitive `answers`), a node that
sends none answers through Decide: the simulator
does not step past a pending decision, so no command ever arrives late, however slow the node's process is."""
import threading
import time

import rospy

from gesture_learning.msg import PendingDecisions
from gesture_learning.srv import Decide, DecideRequest


def segment_key(segment):
    """Key of the decision a finished GestureSegment opens (DecisionBarrier::segmentKey)."""
    return f'{segment.header.frame_id}/segment/{segment.id}'


START = 'start'   # the decision the simulator holds its clock for at start_time, answered by the demonstrator


class Decisions:
    """Answers and opens decisions (the simulator's Decide service) and watches which it waits for."""

    def __init__(self, who, service='/simulator/decide', pending_topic=None):
        self.who = who
        self.service = service
        self.proxy = rospy.ServiceProxy(service, Decide, persistent=False)
        self.cv = threading.Condition()
        self.pending = None   # the last PendingDecisions
        if pending_topic:
            rospy.Subscriber(pending_topic, PendingDecisions, self._on_pending, queue_size=50)

    def _on_pending(self, msg):
        with self.cv:
            self.pending = msg
            self.cv.notify_all()

    def wait_for_service(self, timeout_s):
        self.proxy.wait_for_service(timeout_s)

    def decide(self, answered=(), opened=()):
        """Answers the keys `answered` and opens `opened` ([(key, due in simulated s)]); logs what went wrong."""
        if not answered and not opened:
            return True
        req = DecideRequest(answered=list(answered), opened=[k for k, _ in opened],
                            due=[rospy.Time(float(t)) for _, t in opened])
        try:
            res = self.proxy(req)
        except (rospy.ServiceException, rospy.ROSException) as e:
            rospy.logwarn_throttle(10, f'{self.who}: {self.service} failed ({e}); a simulator with a decision '
                                       f'barrier drops the decision after its decision_timeout_s, and the run is '
                                       f'no longer repeatable')
            return False
        if not res.success:
            rospy.logdebug(f'{self.who}: {self.service}: {res.message}')
        return res.success

    def wait_pending(self, predicate, timeout_s):
        """Waits (wall, at most timeout_s) until the last PendingDecisions satisfies predicate; returns it, or None."""
        deadline = time.monotonic() + timeout_s
        with self.cv:
            while not rospy.is_shutdown():
                if self.pending is not None and predicate(self.pending):
                    return self.pending
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self.cv.wait(min(0.05, left))
        return None

