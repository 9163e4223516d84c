#!/usr/bin/python3
"""rostest of faults in a running experiment. A killed learner node comes back (respawned by roslaunch) with the
table it persisted, the monitor reports the restart, and the learner goes on updating that table. A dead perception
nodelet is reported by the monitor as silent perception, and simulated time goes on. Both show on /diagnostics too
(issue #25): the monitor's learner status WARN after the restart, its perception status ERROR once silent.

What the respawned learner must publish is read from the state file the killed one left (~state_file), with the
learner's own loader, once the killed process is gone: not from the tables this test happened to receive, since a
light can land between the test's last table and the kill. Every wait is for an observable condition under a
wall-clock deadline; the deadlines add up to less than the test's time limit (experiment_faults.test)."""
import os
import shutil
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from gesture_learning.ros import rostest_runner
from rosgraph_msgs.msg import Log

from gesture_learning.learning.session import LearnerSession
from gesture_learning.msg import ConfidenceTable

PKG = 'gesture_learning'
LEARNER = '/learner/learner'
TABLE_TOPIC = '/learner/confidence_table'
# s (wall) each step may take; experiment_faults.test's time-limit covers their sum (465 s) plus start-up
DEADLINES = {'first updates': 150, 'learner exit': 15, 'respawned table': 60, 'restart reported': 30,
             'learning goes on': 120, 'silence reported': 60, 'restart on /diagnostics': 15,
             'silence on /diagnostics': 15}


def wait_until(what, condition, wall_s, describe=lambda: ''):
    """Polls condition() until it is true; fails naming `what` and describe() after `wall_s` wall seconds."""
    deadline = time.monotonic() + wall_s
    while not rospy.is_shutdown():
        if condition():
            return
        if time.monotonic() > deadline:
            raise AssertionError(f'{what}: not within {wall_s:.0f} s wall ({describe()})')
        time.sleep(0.05)
    raise AssertionError(f'{what}: shut down while waiting')


class Tables:
    """Every ConfidenceTable one subscription received. The topic is latched: a new subscription first gets the
    table each publisher published last."""

    def __init__(self):
        self.lock = threading.Lock()
        self.tables = []
        self.sub = rospy.Subscriber(TABLE_TOPIC, ConfidenceTable, self.on_table, queue_size=50)

    def on_table(self, msg):
        with self.lock:
            self.tables.append(msg)

    def snapshot(self):
        with self.lock:
            return list(self.tables)

    def updates(self):
        return [t.updates for t in self.snapshot()]


class Warnings:
    """The experiment monitor's warnings, from /rosout itself (every node publishes there; the aggregating rosout
    node need not run under rostest)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.messages = []
        rospy.Subscriber('/rosout', Log, self.on_log, queue_size=200)

    def on_log(self, msg):
        if msg.name == '/experiment_monitor' and msg.level >= Log.WARN:
            with self.lock:
                self.messages.append(msg.msg)

    def any(self, text):
        with self.lock:
            return any(text in m for m in self.messages)

    def snapshot(self):
        with self.lock:
            return list(self.messages)


class Diagnostics:
    """The last status under each name on /diagnostics."""

    def __init__(self):
        self.lock, self.latest = threading.Lock(), {}
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_array, queue_size=50)

    def on_array(self, msg):
        with self.lock:
            for s in msg.status:
                self.latest[s.name] = s

    def level(self, name):
        with self.lock:
            s = self.latest.get(name)
            return None if s is None else (s.level, s.message, {kv.key: kv.value for kv in s.values})


def node_pid(name):
    uri = rosgraph.Master(rospy.get_name()).lookupNode(name)
    code, msg, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
    if code != 1:
        raise AssertionError(f'{name}: getPid failed: {msg}')
    return int(pid)


def process_gone(pid):
    """True once `pid` has exited (a zombie not yet reaped by roslaunch counts as exited)."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            return f.read().rsplit(')', 1)[1].split()[0] in ('Z', 'X')
    except FileNotFoundError:
        return True


def persisted_table(state_file):
    """(updates, values, best) the learner node resumes from `state_file`: its own loader (LearnerSession.resume,
    with the node's parameters) run on a copy, so that nothing this test does can touch the file itself."""
    cfg = rospy.get_param(LEARNER)
    folder = tempfile.mkdtemp(prefix='experiment_faults_')
    try:
        copy = os.path.join(folder, 'state.json')
        shutil.copyfile(state_file, copy)
        session = LearnerSession(cfg, f'ROS parameters under {LEARNER}', state_path=copy)
        if not session.resume():
            raise AssertionError(f'the killed learner left no state the learner can resume: {session.messages}')
        values, best, updates = session.table()
        return int(updates), [float(v) for v in values.ravel()], [int(b) for b in best]
    finally:
        shutil.rmtree(folder)


class ExperimentFaults(unittest.TestCase):
    def test_a_killed_learner_resumes_and_dead_perception_is_reported(self):
        state_file = rospy.get_param('~state_file')
        warnings, tables, diagnostics = Warnings(), Tables(), Diagnostics()
        wait_until('two table updates', lambda: any(u >= 2 for u in tables.updates()), DEADLINES['first updates'],
                   lambda: f'table updates seen {tables.updates()}')

        pid = node_pid(LEARNER)
        self.assertEqual(rosnode.kill_nodes([LEARNER])[1], [], f'could not kill {LEARNER}')
        wait_until(f'{LEARNER} (pid {pid}) exits', lambda: process_gone(pid), DEADLINES['learner exit'])
        # The killed learner saves nothing more, and the respawned one saves only after its first update (a whole
        # interaction later): the file now holds what the respawned learner resumes.
        updates, values, best = persisted_table(state_file)
        self.assertGreaterEqual(updates, 2)

        # A subscription made now can only connect to the respawned learner; its first table is the one the learner
        # latches when it starts, before it can take any gesture.
        fresh = Tables()
        wait_until('a table from the respawned learner', lambda: fresh.snapshot(), DEADLINES['respawned table'],
                   lambda: f'monitor warnings {warnings.snapshot()}')
        resumed = fresh.snapshot()[0]
        self.assertEqual(resumed.updates, updates, 'the respawned learner did not resume the persisted update count')
        self.assertEqual(list(resumed.values), values, 'the respawned learner lost values of its persisted table')
        self.assertEqual(list(resumed.best), best)
        wait_until('the monitor reports the restart',
                   lambda: warnings.any(f'learner restarted; it resumed its table ({updates} updates)'),
                   DEADLINES['restart reported'], lambda: f'monitor warnings {warnings.snapshot()}')
        learner_status = 'experiment_monitor: learner'
        wait_until('the restart on /diagnostics',
                   lambda: (diagnostics.level(learner_status) or (None,))[0] == DiagnosticStatus.WARN,
                   DEADLINES['restart on /diagnostics'],
                   lambda: f'{learner_status}: {diagnostics.level(learner_status)}')
        self.assertIn('resumed its table', diagnostics.level(learner_status)[1])
        self.assertEqual(diagnostics.level(learner_status)[2]['restarts'], '1')
        wait_until('the learner goes on learning after its restart',
                   lambda: any(u > updates for u in fresh.updates()), DEADLINES['learning goes on'],
                   lambda: f'updates since the restart {fresh.updates()}')

        self.assertEqual(rosnode.kill_nodes(['/learner/perception'])[1], [], 'could not kill /learner/perception')
        t_killed = rospy.get_time()
        wait_until('the monitor reports the silent perception', lambda: warnings.any('perception of learner silent'),
                   DEADLINES['silence reported'], lambda: f'monitor warnings {warnings.snapshot()}')
        perception_status = 'experiment_monitor: perception of learner'
        wait_until('the silent perception on /diagnostics',
                   lambda: (diagnostics.level(perception_status) or (None,))[0] == DiagnosticStatus.ERROR,
                   DEADLINES['silence on /diagnostics'],
                   lambda: f'{perception_status}: {diagnostics.level(perception_status)}')
        self.assertGreater(rospy.get_time(), t_killed, 'simulated time stopped with the perception nodelet')
        self.assertFalse(warnings.any('the run ends here'), 'a dead perception nodelet was taken for a dead simulator')


if __name__ == '__main__':
    rospy.init_node('test_experiment_faults')
    rostest_runner.rosrun(PKG, 'experiment_faults', ExperimentFaults)
