"""Runs a unittest case under rostest and writes its JUnit results with skipped cases marked as skipped.

rostest.rosrun writes results through rosunit's XML runner, whose result class has no addSkip: a skipped case is
written as a pass, so the suite's count says "passed" for a check that never ran. This runner writes every case
with its outcome (passed, failure, error, skipped) to the file rostest names with --gtest_output=xml:PATH, and
otherwise behaves as rostest.rosrun (text mode without that flag; exit 1 when a case failed; ROS shut down)."""
import sys
import time
import traceback
import unittest
import xml.etree.ElementTree as ET

import rospy
import rostest

_XML_FLAG = rostest.XML_OUTPUT_FLAG  # '--gtest_output=xml:'


class _Result(unittest.TestResult):
    """Keeps one (test, seconds, outcome, text) per case, outcome being None, 'failure', 'error' or 'skipped'."""

    def __init__(self):
        super().__init__()
        self.cases, self._start = [], 0.0

    def startTest(self, test):
        super().startTest(test)
        self._start = time.time()

    def _record(self, test, outcome, text=''):
        # a setUpClass error is recorded without startTest: its time is 0, not the epoch
        self.cases.append((test, time.time() - self._start if self._start else 0.0, outcome, text))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._record(test, None)

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._record(test, 'failure', ''.join(traceback.format_exception(*err)))

    def addError(self, test, err):
        super().addError(test, err)
        self._record(test, 'error', ''.join(traceback.format_exception(*err)))

    def addSubTest(self, test, subtest, err):
        super().addSubTest(test, subtest, err)
        if err is not None:  # a failed subTest fails its case (its outcome is recorded when the case ends)
            kind = 'failure' if issubclass(err[0], test.failureException) else 'error'
            self._record(subtest, kind, ''.join(traceback.format_exception(*err)))

    def addUnexpectedSuccess(self, test):
        super().addUnexpectedSuccess(test)
        self._record(test, 'failure', 'unexpected success of a case marked expectedFailure')

    def addExpectedFailure(self, test, err):
        super().addExpectedFailure(test, err)
        self._record(test, None)

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._record(test, 'skipped', reason)


def wait_until(condition, wall_s, what, poll_s=0.01):
    """Polls condition() until it returns something true; returns that, or fails naming `what`. Wall time: the
    conditions are about messages arriving, which is what a loaded machine delays."""
    deadline = time.monotonic() + wall_s
    while not rospy.is_shutdown():
        found = condition()
        if found:
            return found
        if time.monotonic() > deadline:
            raise AssertionError(f'{what}: not within {wall_s:.0f} s (wall)')
        time.sleep(poll_s)
    raise AssertionError(f'{what}: shut down while waiting')


def junit_xml(test_name, result):
    """The JUnit tree of RESULT: a testsuite named TEST_NAME with one testcase per case run."""
    outcomes = [c[2] for c in result.cases]
    suite = ET.Element('testsuite', name=test_name, tests=str(len(outcomes)),
                       failures=str(outcomes.count('failure')), errors=str(outcomes.count('error')),
                       skipped=str(outcomes.count('skipped')))
    for test, seconds, outcome, text in result.cases:
        classname, _, method = test.id().rpartition('.')
        case = ET.SubElement(suite, 'testcase', classname=classname, name=method, time=f'{seconds:.3f}')
        if outcome:
            ET.SubElement(case, outcome, message=text.strip().splitlines()[-1] if text.strip() else '').text = text
    return ET.ElementTree(suite)


def rosrun(package, test_name, case, argv=None):
    """rostest.rosrun(package, test_name, case) with skipped cases written as skipped."""
    argv = sys.argv if argv is None else argv
    result_file = next((a[len(_XML_FLAG):] for a in argv if a.startswith(_XML_FLAG)), None)
    suite = unittest.TestLoader().loadTestsFromTestCase(case)
    if result_file is None:
        result = unittest.TextTestRunner(verbosity=2).run(suite)
    else:
        result = _Result()
        suite.run(result)
        junit_xml(test_name, result).write(result_file, encoding='utf-8', xml_declaration=True)
        for test, seconds, outcome, text in result.cases:
            print(f'[{outcome or "passed"}] {test.id()} ({seconds:.1f} s){": " + text if outcome else ""}')
    rospy.signal_shutdown('test complete')
    sys.exit(0 if result.wasSuccessful() else 1)
