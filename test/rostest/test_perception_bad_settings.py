#!/usr/bin/python3
"""rostest of a bad rosparam setting at manager level (issue #20, point 6).

A second Perception nodelet is loaded into a running manager (TestPattern and a good Perception in it) with the
settings of config/perception.yaml except motion/history: true (a bool where an int is read). It must log an
error naming the key and not start (no feature graph publisher), while the manager keeps its pid, keeps both
nodelets loaded, and the good Perception goes on publishing. (Before settings were checked, roscpp's param()
silently kept the default for a value of the wrong type and the nodelet ran as if nothing were set.)"""
import os
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospkg
import rospy
import yaml
from nodelet.srv import NodeletList, NodeletLoad
from rosgraph_msgs.msg import Log

from gesture_learning.msg import FeatureGraph
from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'
ME = '/test_perception_bad_settings'
MANAGER = '/settings_manager'
BAD = '/bad_perception'


def api(node):
    uri = rosnode.get_api_uri(rosgraph.Master(ME), node)
    if uri is None:
        raise AssertionError(f'{node} is not registered with the master any more')
    return xmlrpc.client.ServerProxy(uri)


def pid_of(node):
    code, _, pid = api(node).getPid(ME)
    assert code == 1, f'{node}: getPid failed'
    return pid


def hears(node, topic):
    """Whether `node` has an open outbound connection on `topic` to this test node (from its bus info)."""
    code, _, info = api(node).getBusInfo(ME)
    assert code == 1, f'{node}: getBusInfo failed'
    # each entry: connection id, destination caller id, direction ('o' = out), transport, topic, connected, ...
    # (this node's name is the one rostest gives it with __name, not ME)
    return any(c[1] == rospy.get_name() and c[2] == 'o' and c[4] == topic and c[5] for c in info)


class BadSettings(unittest.TestCase):
    def setUp(self):
        self.cond = threading.Condition()
        self.good_graphs = 0
        self.errors = []
        rospy.Subscriber('/good/features', FeatureGraph, self.on_graph, queue_size=20)
        rospy.Subscriber('/rosout', Log, self.on_log, queue_size=200)

    def on_graph(self, _msg):
        with self.cond:
            self.good_graphs += 1
            self.cond.notify_all()

    def on_log(self, msg):
        if msg.name == MANAGER and msg.level >= Log.ERROR:
            with self.cond:
                self.errors.append(msg.msg)
                self.cond.notify_all()

    def wait(self, cond, seconds, what):
        deadline = time.time() + seconds
        with self.cond:
            while not cond() and time.time() < deadline and not rospy.is_shutdown():
                self.cond.wait(0.1)
            if not cond():
                self.fail(f'timed out after {seconds} s waiting for {what}; manager errors {self.errors}')

    def test_a_wrong_type_is_refused_and_the_manager_runs_on(self):
        self.wait(lambda: self.good_graphs >= 5, 30, 'the good perception\'s feature graphs')
        pid = pid_of(MANAGER)
        # the manager's log must reach this node before the bad nodelet is loaded: its error is not repeated
        deadline = time.time() + 10
        while not hears(MANAGER, '/rosout'):
            self.assertLess(time.time(), deadline, f'{MANAGER} never connected its /rosout to this test: bus info '
                            f'{api(MANAGER).getBusInfo(ME)[2]}')
            time.sleep(0.1)
        with open(os.path.join(rospkg.RosPack().get_path(PKG), 'config', 'perception.yaml')) as f:
            settings = yaml.safe_load(f) or {}  # the file holds only what differs from the defaults
        settings['detector'] = dict(settings.get('detector') or {}, type='haar')
        settings['motion'] = dict(settings.get('motion') or {}, history=True)  # the fault: a bool for an int setting
        rospy.set_param(BAD, settings)
        rospy.wait_for_service(f'{MANAGER}/load_nodelet', 10)
        load = rospy.ServiceProxy(f'{MANAGER}/load_nodelet', NodeletLoad)
        # loaded without a bond (bond_id empty): it stays until the manager goes, which is all this test needs
        ok = load(name=BAD, type='gesture_learning/Perception',
                  remap_source_args=['/image', '/features'],
                  remap_target_args=['/camera/image_raw', '/bad/features'], my_argv=[], bond_id='').success
        self.assertTrue(ok, 'the manager refused to load the nodelet at all')
        self.wait(lambda: any('bad settings' in e and 'history' in e for e in self.errors), 30,
                  'the error naming motion/history')
        # load_nodelet returns after onInit: by now a started perception would have advertised its graphs
        publishers = dict(rosgraph.Master(ME).getSystemState()[0])
        self.assertNotIn(MANAGER, publishers.get('/bad/features', []), 'the refused perception started anyway')
        # the rest runs on: 10 more graphs from the good perception, same manager process, both still loaded
        with self.cond:
            before = self.good_graphs
        self.wait(lambda: self.good_graphs >= before + 10, 30, 'the good perception after the refusal')
        self.assertEqual(pid_of(MANAGER), pid)
        loaded = rospy.ServiceProxy(f'{MANAGER}/list', NodeletList)().nodelets
        self.assertIn(BAD, loaded)
        self.assertIn('/good/perception', loaded)
        self.assertIn('/test_pattern', loaded)


if __name__ == '__main__':
    rospy.init_node(ME[1:])
    rostest_runner.rosrun(PKG, ME[1:], BadSettings)
