#!/usr/bin/python3
"""rostest of runs that cannot work: the experiment monitor must end them with a report whose problems name the
cause (~expect), within ~within_s wall seconds, instead of running for ever (a simulator that cannot start: the
demonstrator used to wait for its action server without a deadline) or ending with 'problems: none' (a primitives
file without the reactions: every reaction refused).

The time is measured from this test's start, which roslaunch starts after the experiment's nodes: it is at most
the time since the monitor started. A report that comes later is still waited for (up to 3 x within_s), so that a
slow one fails with its time rather than as a missing report."""
import json
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'


def running(node):
    """Does `node`'s process still answer at its XML-RPC address? (A node that ended stays registered with the
    master when it did not unregister; nothing listens at its address then.)"""
    try:
        uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
        xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
        return True
    except (rosgraph.MasterError, OSError):
        return False


class RefusedRun(unittest.TestCase):
    def test_the_monitor_ends_the_run_naming_the_problem(self):
        t0 = time.monotonic()
        report, expect = rospy.get_param('~report'), rospy.get_param('~expect')
        within_s = float(rospy.get_param('~within_s', 30.0))
        health = None
        while health is None and time.monotonic() < t0 + 3 * within_s and not rospy.is_shutdown():
            try:
                with open(report) as f:
                    health = json.load(f)['health']
            except (OSError, ValueError):   # not there yet, or still being written
                time.sleep(0.1)
        elapsed = time.monotonic() - t0
        self.assertIsNotNone(health, f'the monitor wrote no report ({report}) in {elapsed:.0f} s wall')
        self.assertTrue(health['aborted'], health)
        self.assertTrue(any(expect in p for p in health['problems']), health['problems'])
        self.assertLessEqual(elapsed, within_s, f'the report came after {elapsed:.1f} s (wall)')
        # the run is over: the monitor ends itself once the report is written
        deadline = time.monotonic() + 30
        while running('/experiment_monitor') and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertFalse(running('/experiment_monitor'), 'the monitor did not end after its report')


if __name__ == '__main__':
    rospy.init_node('test_experiment_refused')
    rostest_runner.rosrun(PKG, 'experiment_refused', RefusedRun)
