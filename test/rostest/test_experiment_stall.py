#!/usr/bin/python3
"""rostest of a 5 s stall: the nodelet manager (simulator and both pipelines) and then a nodelet loader are stopped
with SIGSTOP for 5 s of wall time, as a loaded machine or a debugger may stop them. Both pipelines must go on
publishing feature graphs afterwards, every loader must still be there, and the monitor must not take the pause
for a dead manager. (bondcpp's 4 s heartbeat timeout used to break the loaders' bonds: they exited, their
nodelets were unloaded, and perception was gone for the rest of the run.)"""
import os
import signal
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from rosgraph_msgs.msg import Log

from gesture_learning.msg import FeatureGraph
from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'
ROBOTS = ('learner', 'demonstrator')
LOADERS = ['/learner/perception', '/learner/recognition', '/demonstrator/perception', '/demonstrator/recognition',
           '/simulator']


def pid_of(node):
    """The process id of a running node, asked through its own XML-RPC API."""
    uri = rosnode.get_api_uri(rosgraph.Master('/test_experiment_stall'), node)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/test_experiment_stall')
    assert code == 1, f'{node}: getPid failed'
    return pid


class Stall(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.graphs = {r: 0 for r in ROBOTS}
        self.warnings = []
        for r in ROBOTS:
            rospy.Subscriber(f'/{r}/features', FeatureGraph, self.on_graph, callback_args=r, queue_size=10)
        rospy.Subscriber('/rosout', Log, self.on_log, queue_size=200)

    def on_graph(self, _msg, robot):
        with self.lock:
            self.graphs[robot] += 1

    def on_log(self, msg):
        if msg.name == '/experiment_monitor' and msg.level >= Log.WARN:
            with self.lock:
                self.warnings.append(msg.msg)

    def wait_for_graphs(self, what, wall_s=60):  # 3 waits + 2 stalls: 190 s, within the 300 s limit
        """Waits until each robot's perception has published 10 more feature graphs than now."""
        with self.lock:
            start = dict(self.graphs)
        deadline = time.time() + wall_s
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if all(self.graphs[r] >= start[r] + 10 for r in ROBOTS):
                    return
            time.sleep(0.2)
        with self.lock:
            self.fail(f'{what}: feature graphs {self.graphs} (from {start}) within {wall_s} s wall; monitor '
                      f'warnings {self.warnings}')

    def stall(self, node, seconds=5.0):
        pid = pid_of(node)
        os.kill(pid, signal.SIGSTOP)
        try:
            time.sleep(seconds)  # the fault itself: a stop of this many wall seconds
        finally:
            os.kill(pid, signal.SIGCONT)

    def test_a_5_s_stall_of_the_manager_or_a_loader_is_survived(self):
        self.wait_for_graphs('before the stall')
        for stalled in ('/experiment_manager', '/learner/perception'):
            self.stall(stalled)
            self.wait_for_graphs(f'after a 5 s stall of {stalled}')
            alive = set(rosnode.get_node_names())
            self.assertEqual([n for n in LOADERS if n not in alive], [], f'loaders gone after stalling {stalled}')
        with self.lock:
            self.assertFalse([m for m in self.warnings if 'the run ends here' in m or 'died' in m], self.warnings)


if __name__ == '__main__':
    rospy.init_node('test_experiment_stall')
    rostest_runner.rosrun(PKG, 'experiment_stall', Stall)
