#!/usr/bin/python3
"""rostest of /diagnostics and live tuning (issue #25, points 3 and 4); the nodes are in diagnostics_tuning.test.

- /broken/recognition has a classifier file of an unknown kind: its "model" status is ERROR and names the file and
  the field; /good/recognition's is OK and names its model.
- /tuned/perception: `dynparam set` on its ~tuning server changes segmenter/start_threshold; the perception's
  status (which lists the live settings in force) shows the new value and one more applied change. Through the
  client API: a value beyond the declared range is clamped to it, and a change that breaks a rule between keys
  (stop_threshold above start_threshold) is refused and answered with the values in force."""
import subprocess
import threading
import time
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from dynamic_reconfigure.client import Client

from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'
ME = 'test_diagnostics_tuning'
TUNING = '/tuned/perception/tuning'
PERCEPTION = 'tuned/perception: perception'


class DiagnosticsAndTuning(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cond = threading.Condition()
        cls.latest = {}   # status name -> the last DiagnosticStatus under it
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diagnostics, queue_size=50)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.cond:
            for s in msg.status:
                cls.latest[s.name] = s
            cls.cond.notify_all()

    def status(self, name, accept, seconds, what):
        """The first status `name` for which accept(status) holds, or a failure naming what was seen."""
        deadline = time.time() + seconds
        with self.cond:
            while time.time() < deadline and not rospy.is_shutdown():
                s = self.latest.get(name)
                if s is not None and accept(s):
                    return s
                self.cond.wait(0.2)
            seen = self.latest.get(name)
        self.fail(f'timed out after {seconds} s waiting for {what}; last {name!r}: '
                  f'{None if seen is None else (seen.level, seen.message, values(seen))}; '
                  f'names seen: {sorted(self.latest)}')

    def test_broken_model_is_an_error_naming_file_and_field(self):
        s = self.status('broken/recognition: model', lambda s: True, 60, "the broken recognition's model status")
        self.assertEqual(s.level, DiagnosticStatus.ERROR, s.message)
        self.assertIn('classifier_unknown_kind.yaml', s.message)
        self.assertIn("'kind'", s.message)

    def test_working_model_is_ok(self):
        s = self.status('good/recognition: model', lambda s: True, 60, "the good recognition's model status")
        self.assertEqual(s.level, DiagnosticStatus.OK, s.message)
        self.assertIn('classifier.yaml', values(s)['classifier file'])
        self.assertEqual(values(s)['classes'], 'hit, hug')

    def test_tuning_changes_the_perception(self):
        # the perception runs: its frames are counted in its status
        s = self.status(PERCEPTION, lambda s: int(values(s).get('frames processed', 0)) >= 5, 60,
                        'the perception status with processed frames')
        self.assertEqual(s.level, DiagnosticStatus.OK, s.message)
        start = float(values(s)['segmenter/start_threshold'])
        applied = int(values(s)['live changes applied'])
        wanted = 0.5 if start != 0.5 else 0.6
        client = Client(TUNING, timeout=60)
        # the command-line tool a person uses
        subprocess.run(['rosrun', 'dynamic_reconfigure', 'dynparam', 'set', TUNING, 'segmenter_start_threshold',
                        str(wanted)], check=True, timeout=60)
        s = self.status(PERCEPTION, lambda s: float(values(s)['segmenter/start_threshold']) == wanted, 60,
                        f'segmenter/start_threshold {wanted} in force')
        self.assertEqual(int(values(s)['live changes applied']), applied + 1)
        self.assertEqual(client.get_configuration(timeout=30)['segmenter_start_threshold'], wanted)
        # beyond the declared range [0, 1]: clamped by dynamic_reconfigure to the end of the range
        answer = client.update_configuration({'segmenter_start_threshold': 5.0})
        self.assertEqual(answer['segmenter_start_threshold'], 1.0)
        # a rule between keys (stop_threshold <= start_threshold) refuses the change; the answer is what is in force
        answer = client.update_configuration({'segmenter_start_threshold': 0.1, 'segmenter_stop_threshold': 0.2})
        self.assertEqual(answer['segmenter_start_threshold'], 1.0)
        self.assertNotEqual(answer['segmenter_stop_threshold'], 0.2)
        s = self.status(PERCEPTION, lambda s: values(s)['last refused change'] != '', 60, 'the refused change')
        self.assertIn('stop_threshold', values(s)['last refused change'])
        self.assertEqual(float(values(s)['segmenter/start_threshold']), 1.0)


def values(status):
    return {kv.key: kv.value for kv in status.values}


if __name__ == '__main__':
    rospy.init_node(ME)
    rostest_runner.rosrun(PKG, ME, DiagnosticsAndTuning)
