"""The test summary cannot say "0 failed" for tests that did not run: scripts/setup/summarise_tests.py on fixture
result folders (a missing file, a crashed rostest, a skipped case, an unreadable file, a recorded runner failure),
the rostest runner's skipped cases, and the expected list against the tests CMake registers."""
import importlib.util
import pathlib
import re
import subprocess
import sys
import unittest

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / 'scripts' / 'setup' / 'summarise_tests.py'
_spec = importlib.util.spec_from_file_location('summarise_tests', SCRIPT)
summarise = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(summarise)


def _suite(path, cases):
    """A JUnit file with CASES: (name, outcome) where outcome is None, 'failure', 'error' or 'skipped'."""
    body = ''.join(f'<testcase classname="c" name="{n}">' + (f'<{o} message="x"/>' if o else '') + '</testcase>'
                   for n, o in cases)
    path.write_text(f'<?xml version="1.0"?><testsuite name="s" tests="{len(cases)}">{body}</testsuite>')


def _rostest(folder, stem, test_name, failed=False, results_written=True, cases=(('a', None),)):
    """A rostest summary file naming its test's own results, as rostest writes them."""
    own = folder / f'rosunit-{test_name}.xml'
    if results_written:
        _suite(own, list(cases))
    failure = '<failure message="test failed"/>' if failed else ''
    (folder / f'rostest-test_rostest_{stem}.xml').write_text(
        f'<?xml version="1.0"?><testsuite tests="1"><testcase classname="r" name="{test_name}">{failure}'
        f'</testcase><system-out>[ROSTEST]test [{test_name}] results are in [{own}]</system-out></testsuite>')


def _tree(root, gtests=('test_a',), rostests=('b',)):
    for g in gtests:
        (root / 'test' / 'cpp').mkdir(parents=True, exist_ok=True)
        (root / 'test' / 'cpp' / f'{g}.cpp').write_text('')
    for r in rostests:
        (root / 'test' / 'rostest').mkdir(parents=True, exist_ok=True)
        (root / 'test' / 'rostest' / f'{r}.test').write_text('<launch/>')
    return root


def _run(folder, tree=None):
    args = [sys.executable, str(SCRIPT), str(folder)] + (['--expect-from', str(tree)] if tree else [])
    p = subprocess.run(args, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout.strip().splitlines()


@pytest.fixture
def complete(tmp_path):
    """A tree with one gtest and one rostest, and a results folder holding every expected file, all passing (the
    install check's with no case, so that the counts below are the other files')."""
    tree, results = _tree(tmp_path / 'pkg'), tmp_path / 'results'
    results.mkdir()
    _suite(results / 'gtest-test_a.xml', [('one', None), ('two', None)])
    _rostest(results, 'b', 'b_test')
    _suite(results / 'pytest.xml', [('p', None)])
    _suite(results / 'install_check.xml', [])
    return tree, results


def test_all_present_and_passing(complete):
    rc, lines = _run(complete[1], complete[0])
    assert (rc, lines) == (0, ['4 passed, 0 failed'])


def test_a_missing_result_file_is_a_failure(complete):
    tree, results = complete
    (results / 'gtest-test_a.xml').unlink()
    rc, lines = _run(results, tree)
    assert rc == 1
    assert lines[-1] == '2 passed, 1 failed'
    assert any('gtest-test_a.xml: missing' in line for line in lines[:-1])


def test_without_the_expected_list_a_missing_file_goes_unnoticed(complete):
    # what the summary did before: the reason --expect-from exists
    (complete[1] / 'gtest-test_a.xml').unlink()
    assert _run(complete[1]) == (0, ['2 passed, 0 failed'])


def test_a_crashed_rostest_that_wrote_no_results_is_a_failure(complete):
    tree, results = complete
    for f in results.glob('*b_test*'):
        f.unlink()
    for f in results.glob('rostest-*'):
        f.unlink()
    _rostest(results, 'b', 'b_test', failed=True, results_written=False)
    rc, lines = _run(results, tree)
    assert rc == 1 and lines[-1] == '3 passed, 1 failed'
    assert any('rosunit-b_test.xml' in line and 'no results' in line for line in lines[:-1])


def test_a_failed_rostest_is_counted_once(complete):
    tree, results = complete
    for f in list(results.glob('*b_test*')) + list(results.glob('rostest-*')):
        f.unlink()
    _rostest(results, 'b', 'b_test', failed=True, cases=[('a', 'failure'), ('b', None)])
    rc, lines = _run(results, tree)
    assert rc == 1 and lines[-1] == '4 passed, 1 failed'


def test_a_rostest_that_failed_outside_its_cases_is_a_failure(complete):
    # e.g. a time limit hit after the cases wrote their results
    tree, results = complete
    for f in results.glob('rostest-*'):
        f.unlink()
    _rostest(results, 'b', 'b_test', failed=True)
    rc, lines = _run(results, tree)
    assert rc == 1 and lines[-1] == '4 passed, 1 failed'


def test_skipped_cases_are_counted_as_skipped(complete):
    tree, results = complete
    _suite(results / 'pytest.xml', [('p', None), ('q', 'skipped')])
    assert _run(results, tree) == (0, ['4 passed, 0 failed, 1 skipped'])


def test_an_unreadable_file_is_a_failure(complete):
    tree, results = complete
    (results / 'pytest.xml').write_text('<testsuite><testcase')
    rc, lines = _run(results, tree)
    assert rc == 1 and lines[-1] == '3 passed, 1 failed'


def test_nothing_ran_is_not_a_success(tmp_path):
    rc, lines = _run(tmp_path)
    assert rc == 1 and lines[-1] == '0 passed, 0 failed'


def test_a_recorded_runner_failure_counts(complete):
    tree, results = complete
    subprocess.run([sys.executable, str(SCRIPT), '--record-failure', str(results / 'pytest_exit.xml'), 'pytest',
                    'pytest collected no tests (exit 5)'], check=True, timeout=60)
    rc, lines = _run(results, tree)
    assert rc == 1 and lines[-1] == '4 passed, 1 failed'
    assert any('pytest_exit.xml' in line for line in lines[:-1])


def test_the_closing_line_is_last_after_every_explanation(complete):
    tree, results = complete
    (results / 'gtest-test_a.xml').unlink()
    _suite(results / 'pytest.xml', [('p', 'failure')])
    rc, lines = _run(results, tree)
    assert rc == 1
    assert re.fullmatch(r'\d+ passed, \d+ failed(, \d+ skipped)?', lines[-1])
    assert all(line.startswith('FAILED') for line in lines[:-1]) and len(lines) == 3


def test_the_rostest_runner_writes_skipped_cases_as_skipped(tmp_path):
    rostest_runner = pytest.importorskip('gesture_learning.ros.rostest_runner')

    class Case(unittest.TestCase):
        def test_runs(self):
            pass

        def test_skips(self):
            self.skipTest('not in this launch')

        def test_fails(self):
            self.fail('on purpose')

    result = rostest_runner._Result()
    unittest.TestLoader().loadTestsFromTestCase(Case).run(result)
    path = tmp_path / 'rosunit-case.xml'
    rostest_runner.junit_xml('case', result).write(path, encoding='utf-8', xml_declaration=True)
    tally = summarise.count(tmp_path)
    assert (tally.passed, tally.failed, tally.skipped) == (1, 1, 1)


def test_the_expected_list_is_what_cmake_registers():
    """Every gtest file and .test launch of the tree is registered in cmake/, and nothing registered is unexpected:
    otherwise a test would be expected and never built (a failure every run) or built and never expected."""
    cmake = '\n'.join(p.read_text() for p in (ROOT / 'cmake').glob('*.cmake'))
    registered = {f'gtest-{m}.xml' for m in re.findall(r'^(?:gl|catkin)_add_gtest\((\w+) ', cmake, re.M)}
    registered |= {f'rostest-test_rostest_{m}.xml' for m in re.findall(r'test/rostest/(\w+)\.test', cmake)}
    registered |= {'pytest.xml', 'install_check.xml'}    # both written by scripts/setup/run_tests.sh
    assert set(summarise.expected_results(ROOT)) == registered
