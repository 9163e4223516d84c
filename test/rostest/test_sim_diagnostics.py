#!/usr/bin/python3
"""rostest of the simulator's /diagnostics (issue #25, point 3), in sim_lockstep.test: with both perceptions in its
manager, its "simulator" status is OK, each camera meets camera_rate (frames per simulated second) and the lockstep
has waited for the consumers without hitting consumer_timeout."""
import threading
import time
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'


class SimulatorDiagnostics(unittest.TestCase):
    def test_cameras_meet_their_rate_and_the_lockstep_keeps_up(self):
        cond, latest = threading.Condition(), {}

        def on_diagnostics(msg):
            with cond:
                for s in msg.status:
                    latest[s.name] = s
                cond.notify_all()
        rospy.Subscriber('/diagnostics', DiagnosticArray, on_diagnostics, queue_size=50)

        def values(s):
            return {kv.key: kv.value for kv in s.values}

        def ok(name, extra=lambda s: True):
            s = latest.get(name)
            return s is not None and s.level == DiagnosticStatus.OK and extra(s)
        wanted = {
            'simulator: simulator': lambda s: True,
            'simulator: learner camera': lambda s: 'frequency' in s.message.lower(),
            'simulator: demonstrator camera': lambda s: 'frequency' in s.message.lower(),
            'simulator: lockstep': lambda s: int(values(s)['waits']) > 0,
        }
        deadline = time.time() + 60
        with cond:
            while not all(ok(n, f) for n, f in wanted.items()) and time.time() < deadline and not rospy.is_shutdown():
                cond.wait(0.5)
            seen = {n: (latest[n].level, latest[n].message, values(latest[n])) for n in wanted if n in latest}
        for n, f in wanted.items():
            self.assertTrue(ok(n, f), f'{n} not OK in 60 s: {seen.get(n)}; names seen {sorted(latest)}')
        self.assertEqual(values(latest['simulator: lockstep'])['waits that hit consumer_timeout'], '0')


if __name__ == '__main__':
    rospy.init_node('test_sim_diagnostics')
    rostest_runner.rosrun(PKG, 'test_sim_diagnostics', SimulatorDiagnostics)
