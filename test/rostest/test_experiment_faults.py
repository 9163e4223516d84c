#!/usr/bin/python3
"""rostest of faults in a running experiment. A killed learner node comes back (respawned by roslaunch) with the
table it persisted, the monitor reports the restart, and the learner goes on updating that table. A dead perception
nodelet is reported by the monitor as silent perception, and simulated time goes on."""
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Log

from gesture_learning.msg import ConfidenceTable

PKG = 'gesture_learning'


class Watch:
    def __init__(self):
        self.lock = threading.Lock()
        self.tables, self.warnings = [], []
        rospy.Subscriber('/learner/confidence_table', ConfidenceTable, self.on_table, queue_size=50)
        # /rosout itself: every node publishes there (the aggregating rosout node need not run under rostest)
        rospy.Subscriber('/rosout', Log, self.on_log, queue_size=200)

    def on_table(self, msg):
        with self.lock:
            self.tables.append(msg)

    def on_log(self, msg):
        if msg.name == '/experiment_monitor' and msg.level >= Log.WARN:
            with self.lock:
                self.warnings.append(msg.msg)

    def wait_for(self, what, condition, wall_s):
        deadline = time.time() + wall_s
        while not rospy.is_shutdown() and time.time() < deadline:
            with self.lock:
                if condition():
                    return
            time.sleep(0.2)
        with self.lock:
            tables = [t.updates for t in self.tables]
            warnings = list(self.warnings)
        raise AssertionError(f'{what}: not within {wall_s:.0f} s wall (table updates seen {tables}; monitor '
                             f'warnings {warnings})')


class ExperimentFaults(unittest.TestCase):
    def test_a_killed_learner_resumes_and_dead_perception_is_reported(self):
        w = Watch()
        w.wait_for('two table updates', lambda: w.tables and w.tables[-1].updates >= 2, 150)
        with w.lock:
            before = w.tables[-1]
            seen = len(w.tables)
        self.assertEqual(rosnode.kill_nodes(['/learner/learner'])[1], [], 'could not kill /learner/learner')
        # the respawned learner publishes its resumed table (same update count); the monitor names the restart
        w.wait_for('the monitor reports the restart',
                   lambda: any('learner restarted; it resumed its table' in m for m in w.warnings), 60)
        with w.lock:
            after_restart = [t for t in w.tables[seen:] if t.updates <= before.updates]
        self.assertTrue(after_restart, 'no table from the respawned learner')
        resumed = after_restart[-1]
        # a light may have come between `before` and the kill: the resumed table is the last one persisted
        self.assertGreaterEqual(resumed.updates, before.updates)
        with w.lock:
            persisted = [t for t in w.tables[:seen + 1] if t.updates == resumed.updates]
        if persisted:
            self.assertEqual(list(resumed.values), list(persisted[-1].values), 'the resumed table lost values')
        w.wait_for('the learner goes on learning after its restart',
                   lambda: w.tables[-1].updates > resumed.updates, 120)

        self.assertEqual(rosnode.kill_nodes(['/learner/perception'])[1], [], 'could not kill /learner/perception')
        t_killed = rospy.get_time()
        w.wait_for('the monitor reports the silent perception',
                   lambda: any('perception of learner silent' in m for m in w.warnings), 60)
        self.assertGreater(rospy.get_time(), t_killed, 'simulated time stopped with the perception nodelet')
        with w.lock:
            self.assertFalse(any('the run ends here' in m for m in w.warnings),
                             'a dead perception nodelet was taken for a dead simulator')


if __name__ == '__main__':
    rospy.init_node('test_experiment_faults')
    rostest.rosrun(PKG, 'experiment_faults', ExperimentFaults)
