#!/usr/bin/python3
"""rostest of a demonstrator stuck at start-up: it subscribes again to the topic that sends nothing (warning each
time), and the monitor ends the run with a report naming the stuck demonstrator, and says so on /diagnostics
(issue #25: "experiment_monitor: demonstrator" at ERROR)."""
import json
import threading
import time
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from gesture_learning.ros import rostest_runner
from rosgraph_msgs.msg import Log

PKG = 'gesture_learning'


class StuckDemonstrator(unittest.TestCase):
    def test_the_monitor_ends_the_run_and_says_the_demonstrator_is_stuck(self):
        report = rospy.get_param('~report')
        lock, warnings = threading.Lock(), {'/demonstrator/demonstrator': [], '/experiment_monitor': []}

        def on_log(msg):
            if msg.name in warnings and msg.level >= Log.WARN:
                with lock:
                    warnings[msg.name].append(msg.msg)
        rospy.Subscriber('/rosout', Log, on_log, queue_size=200)
        statuses = []   # the monitor's demonstrator statuses, in order

        def on_diagnostics(msg):
            with lock:
                statuses.extend(s for s in msg.status if s.name == 'experiment_monitor: demonstrator')
        rospy.Subscriber('/diagnostics', DiagnosticArray, on_diagnostics, queue_size=50)
        deadline, health = time.time() + 150, None
        while health is None and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
            try:
                with open(report) as f:
                    health = json.load(f)['health']
            except (OSError, ValueError):  # not there yet, or still being written
                pass
        self.assertIsNotNone(health, f'the monitor wrote no report ({report}) in 150 s wall')
        self.assertTrue(health['aborted'], health)
        self.assertTrue(any('no interaction for' in p and 'demonstrator is stuck' in p for p in health['problems']),
                        health['problems'])
        with lock:
            renewals = [m for m in warnings['/demonstrator/demonstrator'] if 'subscribing again' in m]
        self.assertTrue(renewals and '/nobody/features' in renewals[0], warnings)
        # published before the report is written: by now it is here, or on its way
        deadline = time.time() + 30
        while time.time() < deadline and not rospy.is_shutdown():
            with lock:
                stuck = [s for s in statuses if s.level == DiagnosticStatus.ERROR]
            if stuck:
                break
            time.sleep(0.2)
        with lock:
            seen = [(s.level, s.message) for s in statuses[-3:]]
        self.assertTrue(stuck, f'no ERROR status of the demonstrator on /diagnostics; last seen: {seen}')
        self.assertIn('demonstrator is stuck', stuck[0].message)


if __name__ == '__main__':
    rospy.init_node('test_experiment_stuck')
    rostest_runner.rosrun(PKG, 'stuck_demonstrator', StuckDemonstrator)
