#!/usr/bin/python3
"""rostest of the learner node: a stub ExecutePrimitive action server and scripted classifications and lights.

The test plays both the recogniser and the demonstrator: it publishes a classification, answers the node's
action goal, lights green when the reaction was the expected one and red otherwise. It starts the node itself
(so that it can kill it and start it again) and checks that the node reacts, updates, publishes the table and
the markers, resumes its table after the restart, and sets a corrupt state file aside; that it starts, runs
and learns on a state file of random bytes (set aside and reported) instead of crash-looping; and that its
dynamic_reconfigure server (~tuning, issue #25) starts from the values in force and changes them live."""
import os
import random
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import actionlib
import roslib.packages
import rospkg
import rospy
from dynamic_reconfigure.client import Client
from gesture_learning.ros import rostest_runner
from rosgraph_msgs.msg import Log
import yaml
from visualization_msgs.msg import Marker, MarkerArray

from gesture_learning.learning.settings import LEARNING
from gesture_learning.msg import (ConfidenceTable, ExecutePrimitiveAction, ExecutePrimitiveResult, FeedbackLight,
                                  GestureClassification)

PKG = 'gesture_learning'
NODE = '/learner'
SCRIPT = [('hit', [0.85, 0.15]), ('hug', [0.1, 0.9]), ('hit', [0.7, 0.3]), ('hug', [0.2, 0.8]),
          ('hit', [0.9, 0.1]), ('hug', [0.05, 0.95])]


class StubDemonstrator:
    """The stub action server (records each goal, succeeds) plus topic handles."""

    def __init__(self):
        self.goals = []
        self.goal_event = threading.Condition()
        self.server = actionlib.SimpleActionServer('/execute_primitive', ExecutePrimitiveAction, self.execute,
                                                   auto_start=False)
        self.server.start()
        self.gesture_pub = rospy.Publisher('/gesture', GestureClassification, queue_size=5)
        self.light_pub = rospy.Publisher('/feedback_light', FeedbackLight, queue_size=30)
        self.table = None
        self.markers = None
        rospy.Subscriber('/confidence_table', ConfidenceTable, self.on_table)
        rospy.Subscriber('/learner_markers', MarkerArray, self.on_markers)

    def execute(self, goal):
        rospy.sleep(0.2)  # a reaction takes time
        with self.goal_event:
            self.goals.append(goal)
            self.goal_event.notify_all()
        now = rospy.Time.now()
        self.server.set_succeeded(ExecutePrimitiveResult(success=True, start=now, end=now,
                                                         duration=rospy.Duration(0.2)))

    def on_table(self, msg):
        self.table = msg

    def on_markers(self, msg):
        self.markers = msg

    def light(self, colour):
        m = FeedbackLight(colour=colour, confidence=0.95, lit_fraction=0.8)
        m.header.stamp = rospy.Time.now()
        self.light_pub.publish(m)

    def classification(self, label, probs):
        m = GestureClassification(valid=True, label=label, confidence=max(probs), class_names=['hit', 'hug'],
                                  probabilities=probs)
        m.header.stamp = rospy.Time.now()
        self.gesture_pub.publish(m)


def wait_for(cond, timeout, what):
    end = time.time() + timeout
    while time.time() < end and not rospy.is_shutdown():
        if cond():
            return
        time.sleep(0.05)
    raise AssertionError(f'timed out after {timeout} s waiting for {what}')


class TestLearnerNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_learner_node')
        cls.tmp = tempfile.mkdtemp(prefix='learner_node_test_')
        cls.state_path = os.path.join(cls.tmp, 'state.json')
        # config/learning.yaml holds only what differs from the declarations (LEARNING), so the node gets it and
        # these over it, as a launch file loads them
        with open(os.path.join(rospkg.RosPack().get_path(PKG), 'config', 'learning.yaml')) as f:
            cfg = yaml.safe_load(f) or {}
        cfg.setdefault('persistence', {})['path'] = cls.state_path
        node = cfg.setdefault('node', {})
        node['action'] = '/execute_primitive'
        node['feedback_timeout'] = 10.0
        for k in ('gesture_topic', 'light_topic', 'table_topic', 'marker_topic'):
            node[k] = '/' + node.get(k, LEARNING.default(f'node.{k}'))
        # a 2 x 2 table of its own (config/gesture_sets/two.yaml has three reactions): the scripted lights below
        # follow this mapping
        cls.mapping = {'hit': 'evade', 'hug': 'hug_back'}
        cfg['gestures'], cfg['reactions'] = list(cls.mapping), list(cls.mapping.values())
        rospy.set_param(NODE, cfg)
        cls.stub = StubDemonstrator()
        cls.proc = None

    @classmethod
    def tearDownClass(cls):
        cls.stop_node()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def start_node(cls, stderr=None):
        cls.stub.table = None
        # find_node prefers the devel-space relay (what roslaunch would run); plain rosrun would also find the
        # copies catkin leaves under the workspace inside the source tree and ask which one to run
        exe = roslib.packages.find_node(PKG, 'learner_node')[0]
        cls.proc = subprocess.Popen([exe, f'__name:={NODE[1:]}'], stderr=stderr)

    @classmethod
    def stop_node(cls, sig=signal.SIGINT):
        if cls.proc is not None and cls.proc.poll() is None:
            cls.proc.send_signal(sig)
            try:
                cls.proc.wait(10)
            except subprocess.TimeoutExpired:
                cls.proc.kill()
                cls.proc.wait()
        cls.proc = None

    def interact(self, label, probs):
        """One interaction; returns (reaction name, green) once the node published the updated table."""
        stub = self.stub
        before = stub.table.updates
        n_goals = len(stub.goals)
        stub.light(FeedbackLight.OFF)
        end = time.time() + 20
        while len(stub.goals) == n_goals:  # re-publish until the node has subscribed and reacted
            self.assertLess(time.time(), end, f'the node never reacted to {label!r}')
            stub.classification(label, probs)
            with stub.goal_event:
                stub.goal_event.wait(0.5)
        reaction = stub.goals[-1].name
        self.assertIn(reaction, ['evade', 'hug_back'])
        green = reaction == self.mapping[label]
        colour = FeedbackLight.GREEN if green else FeedbackLight.RED
        end = time.time() + 15
        while stub.table.updates == before:  # the light stays on (as the demonstrator's LEDs do) until seen
            self.assertLess(time.time(), end, 'the node never applied the feedback light')
            rospy.sleep(0.3)  # after the reaction's end
            stub.light(colour)
        self.assertEqual(stub.table.updates, before + 1)
        stub.light(FeedbackLight.OFF)
        return reaction, green

    def test_a_state_file_of_random_bytes_is_set_aside_and_the_node_runs(self):
        """Issue #20 (6): the node read the state file as text, so bytes that are not UTF-8 raised
        UnicodeDecodeError outside the 'not valid JSON' check: a traceback, and under roslaunch's respawn a crash
        loop. Now the file must be moved aside unchanged, the move reported, and the node must run and learn."""
        stub = self.stub
        folder = os.path.join(self.tmp, 'random_bytes')
        os.makedirs(folder)
        path = os.path.join(folder, 'state.json')
        junk = random.Random(20).randbytes(4096)  # seeded: the same bytes every run
        with self.assertRaises(UnicodeDecodeError):  # what the test is about: not even text
            junk.decode('utf-8')
        with open(path, 'wb') as f:
            f.write(junk)
        rospy.set_param(f'{NODE}/persistence/path', path)
        self.addCleanup(rospy.set_param, f'{NODE}/persistence/path', self.state_path)  # for the other case
        stderr_path = os.path.join(folder, 'learner.stderr')
        with open(stderr_path, 'wb') as stderr:  # rospy writes logerr to stderr: the report is read there, as a
            self.start_node(stderr=stderr)       # /rosout subscription could miss what is logged at start-up
        self.addCleanup(self.stop_node)
        wait_for(lambda: stub.table is not None or self.proc.poll() is not None, 30,
                 'the ConfidenceTable on a state file of random bytes')
        self.assertIsNone(self.proc.poll(), f'the learner node exited ({self.proc.returncode}) on random bytes')
        self.assertEqual(stub.table.updates, 0)
        aside = [n for n in os.listdir(folder) if n.startswith('state.json.corrupt-')]
        self.assertEqual(len(aside), 1, os.listdir(folder))
        with open(os.path.join(folder, aside[0]), 'rb') as f:
            self.assertEqual(f.read(), junk, 'the file set aside is not the file as it was')
        wait_for(lambda: aside[0] in open(stderr_path, errors='replace').read(), 10,
                 'the node to report where it moved the file')
        self.assertIn('not UTF-8', open(stderr_path, errors='replace').read())
        # and it runs: one interaction, learnt and saved to a fresh, readable state file
        self.interact('hit', [0.8, 0.2])
        self.assertEqual(stub.table.updates, 1)
        self.assertIsNone(self.proc.poll())
        wait_for(lambda: os.path.exists(path), 10, 'the new state file')

    def test_reacts_updates_publishes_resumes_and_sets_aside_a_corrupt_state(self):
        stub = self.stub
        self.start_node()
        wait_for(lambda: stub.table is not None, 30, 'the first ConfidenceTable')
        self.assertEqual(stub.table.updates, 0)
        self.assertEqual(list(stub.table.gestures), ['hit', 'hug'])
        self.assertEqual(list(stub.table.reactions), ['evade', 'hug_back'])
        self.assertEqual(stub.table.learner, 'bayes')
        history = []
        for label, probs in SCRIPT:
            prev = list(stub.table.values)
            reaction, green = self.interact(label, probs)
            history.append((label, reaction, green))
            row, col = ['hit', 'hug'].index(label), ['evade', 'hug_back'].index(reaction)
            now = list(stub.table.values)
            # green raises the belief in (gesture, reaction), red lowers it
            if green:
                self.assertGreater(now[row * 2 + col], prev[row * 2 + col], history)
            else:
                self.assertLess(now[row * 2 + col], prev[row * 2 + col], history)
        self.assertEqual(stub.table.updates, len(SCRIPT))
        # truthful feedback six times: the table has the expected mapping
        self.assertEqual(list(stub.table.best), [0, 1], (history, list(stub.table.values)))
        # markers: one cube per table cell, labels, and the sphere in the last light's colour
        wait_for(lambda: stub.markers is not None, 5, 'markers')
        cubes = [m for m in stub.markers.markers if m.ns == 'confidence_table']
        self.assertEqual(len(cubes), 4)
        self.assertTrue(all(m.type == Marker.CUBE for m in cubes))
        sphere = [m for m in stub.markers.markers if m.ns == 'feedback_light']
        self.assertEqual(len(sphere), 1)
        self.assertEqual(sphere[0].type, Marker.SPHERE)
        last_green = history[-1][2]
        self.assertEqual((sphere[0].color.r, sphere[0].color.g), (0.0, 1.0) if last_green else (1.0, 0.0))
        self.assertTrue(os.path.exists(self.state_path))
        # kill hard and restart: the table comes back as it was
        saved = (list(stub.table.values), list(stub.table.best), stub.table.updates)
        self.stop_node(signal.SIGKILL)
        self.start_node()
        wait_for(lambda: stub.table is not None, 30, 'the ConfidenceTable after the restart')
        self.assertEqual((list(stub.table.values), list(stub.table.best), stub.table.updates), saved)
        # and it keeps learning from there
        self.interact('hit', [0.8, 0.2])
        self.assertEqual(stub.table.updates, saved[2] + 1)
        # a damaged state file is set aside (kept as it was) and the node starts afresh
        self.stop_node()
        with open(self.state_path, 'w') as f:
            f.write('{"format": "gesture_learning/learner_state", "payload": {"upd')
        self.start_node()
        wait_for(lambda: stub.table is not None, 30, 'the ConfidenceTable after starting on a corrupt file')
        self.assertEqual(stub.table.updates, 0)
        aside = [n for n in os.listdir(self.tmp) if n.startswith('state.json.corrupt-')]
        self.assertEqual(len(aside), 1, os.listdir(self.tmp))
        with open(os.path.join(self.tmp, aside[0])) as f:
            self.assertIn('"payload": {"upd', f.read())

    def test_tuning_changes_the_running_learner(self):
        """A live change through dynamic_reconfigure: min_classification_confidence raised above the
        classifications' confidence makes the node ignore them (it says so), lowered again it reacts; a hazard
        beyond its declared range [0, 1) is clamped into it."""
        stub = self.stub
        folder = os.path.join(self.tmp, 'tuning')
        os.makedirs(folder)
        rospy.set_param(f'{NODE}/persistence/path', os.path.join(folder, 'state.json'))
        self.addCleanup(rospy.set_param, f'{NODE}/persistence/path', self.state_path)
        ignored = threading.Event()

        def on_log(msg):
            if msg.name == NODE and "ignoring 'hit' at confidence 0.80" in msg.msg:
                ignored.set()
        rospy.Subscriber('/rosout', Log, on_log, queue_size=100)
        self.start_node()
        self.addCleanup(self.stop_node)
        wait_for(lambda: stub.table is not None, 30, 'the first ConfidenceTable')
        client = Client(f'{NODE}/tuning', timeout=30)
        config = client.get_configuration(timeout=30)
        # the values in force (the declarations here), not whatever the generated defaults say
        self.assertEqual(config['learner_bayes_policy'], LEARNING.default('learner.bayes.policy'))
        self.assertEqual(config['node_min_classification_confidence'],
                         LEARNING.default('node.min_classification_confidence'))
        answer = client.update_configuration({'node_min_classification_confidence': 0.95,
                                              'learner_bayes_policy': 'thompson'})
        self.assertEqual(answer['node_min_classification_confidence'], 0.95)
        self.assertEqual(answer['learner_bayes_policy'], 'thompson')
        goals = len(stub.goals)
        end = time.time() + 30
        while not ignored.is_set():   # the node logs each ignored classification (throttled)
            self.assertLess(time.time(), end, 'the node never said it ignored a classification below 0.95')
            stub.classification('hit', [0.8, 0.2])
            ignored.wait(0.5)
        self.assertEqual(len(stub.goals), goals, 'the node reacted to a classification below the new threshold')
        answer = client.update_configuration({'node_min_classification_confidence': 0.0, 'learner_bayes_hazard': 5.0})
        self.assertEqual(answer['node_min_classification_confidence'], 0.0)
        self.assertLess(answer['learner_bayes_hazard'], 1.0)
        self.assertGreater(answer['learner_bayes_hazard'], 0.99)
        self.interact('hit', [0.8, 0.2])   # reacts again, and learns
        self.assertEqual(stub.table.updates, 1)


if __name__ == '__main__':
    rostest_runner.rosrun(PKG, 'test_learner_node', TestLearnerNode)
