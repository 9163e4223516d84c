#!/usr/bin/python3
"""rostest of a gesture that overruns its deadline (experiment_gesture_overrun.test): the demonstrator cancels it
at its deadline (expected duration from ~primitives_file + ~overrun_s) and the experiment monitor reports it.

Simulated-time facts: the demonstrator's first gesture ends failed, after at least its deadline and well before
its own (20 times slower) end; the wall clock only bounds the waits."""
import threading
import time
import unittest

import rospy
from gesture_learning.ros import rostest_runner
from rosgraph_msgs.msg import Log

from gesture_learning.msg import PrimitiveEvent
from gesture_learning.ros.demonstrator_bridge import read_primitives

PKG = 'gesture_learning'


class GestureOverrun(unittest.TestCase):
    def test_the_demonstrator_cancels_and_the_monitor_reports(self):
        lock, events, logs = threading.Lock(), [], {'/demonstrator/demonstrator': [], '/experiment_monitor': []}

        def on_event(msg):
            with lock:
                events.append(msg)

        def on_log(msg):
            if msg.name in logs and msg.level >= Log.WARN:
                with lock:
                    logs[msg.name].append(msg.msg)
        rospy.Subscriber('/primitive_events', PrimitiveEvent, on_event, queue_size=100)
        rospy.Subscriber('/rosout', Log, on_log, queue_size=200)

        def first_demonstrator(phase):
            with lock:
                return next((e for e in events if e.robot == 'demonstrator' and e.phase == phase), None)
        deadline = time.monotonic() + 150
        while first_demonstrator(PrimitiveEvent.ENDED) is None and time.monotonic() < deadline:
            time.sleep(0.1)
        started, ended = first_demonstrator(PrimitiveEvent.STARTED), first_demonstrator(PrimitiveEvent.ENDED)
        self.assertIsNotNone(ended, 'no gesture of the demonstrator ended within 150 s (wall)')
        self.assertIsNotNone(started, 'its STARTED event is missing')
        expected = read_primitives(rospy.get_param("~primitives_file"))[started.primitive]
        allowed = expected + float(rospy.get_param('~overrun_s'))
        ran = (ended.header.stamp - started.header.stamp).to_sec()
        self.assertFalse(ended.success, 'the gesture was not stopped')
        self.assertGreaterEqual(ran, allowed - 0.5, f'{started.primitive} stopped after {ran:.2f} s, before its deadline')
        self.assertLess(ran, 20 * expected - 1.0, f'{started.primitive} ran to its own end ({ran:.2f} s): not cancelled')

        def said(who, text):
            with lock:
                return any(text in m for m in logs[who])
        deadline = time.monotonic() + 30
        while not (said('/demonstrator/demonstrator', 'cancelled it') and said('/experiment_monitor', 'past its')) \
                and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertTrue(said('/demonstrator/demonstrator', f'gesture {started.primitive} still running after its '
                             f'deadline'), logs)
        self.assertTrue(said('/experiment_monitor', f"demonstrator's primitive '{started.primitive}'"), logs)


if __name__ == '__main__':
    rospy.init_node('test_experiment_overrun')
    rostest_runner.rosrun(PKG, 'gesture_overrun', GestureOverrun)
