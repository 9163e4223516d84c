#!/usr/bin/python3
"""Counts every test case in the JUnit XML files under a results folder (gtest, rostest, pytest) and prints one
closing line 'N passed, N failed' (', N skipped' when any were skipped), last, after every explanation.

The count cannot say "0 failed" for tests that never ran: with --expect-from ROOT, every result file the tree
promises (one per gtest file test/cpp/test_*.cpp, one per rostest launch test/rostest/*.test, pytest's and the
install check's) must exist, and each missing one counts as a failure. A rostest whose own test wrote no results (it
crashed, or timed out before writing) counts as a failure too. Exits 1 when anything failed or nothing ran."""
import argparse
import pathlib
import re
import sys
import xml.etree.ElementTree as ET


def expected_results(root):
    """The result files that the tree at ROOT promises, by the names catkin gives them."""
    root = pathlib.Path(root)
    names = [f'gtest-{p.stem}.xml' for p in sorted((root / 'test' / 'cpp').glob('test_*.cpp'))]
    names += [f'rostest-test_rostest_{p.stem}.xml' for p in sorted((root / 'test' / 'rostest').glob('*.test'))]
    return names + ['pytest.xml', 'install_check.xml']   # install_check.xml: run_tests.sh's check_install.py


def _parse(path):
    """The root element, or None with the reason when the file cannot be read as XML."""
    try:
        return ET.parse(path).getroot(), None
    except (ET.ParseError, OSError) as e:
        return None, str(e)


def _has_failure(root):
    return root is None or any(c.find('failure') is not None or c.find('error') is not None
                               for c in root.iter('testcase'))


def _results_named_in(rostest_xml):
    """The result files a rostest summary says its tests wrote (whether or not they exist)."""
    text = pathlib.Path(rostest_xml).read_text(errors='replace')
    return [pathlib.Path(p) for p in re.findall(r'results are in \[([^\]]+)\]', text)]


class Tally:
    def __init__(self):
        self.passed = self.failed = self.skipped = 0
        self.failures = []

    def fail(self, what):
        self.failed += 1
        self.failures.append(what)

    def line(self):
        text = f'{self.passed} passed, {self.failed} failed'
        return text + (f', {self.skipped} skipped' if self.skipped else '')


def count(folder, expected=()):
    """Tally of every case under FOLDER; each name in EXPECTED without a file anywhere under it is a failure."""
    tally = Tally()
    paths = sorted(pathlib.Path(folder).rglob('*.xml'))
    present = {p.name for p in paths}
    for name in expected:
        if name not in present:
            tally.fail(f'{name}: missing (the test did not run, or wrote no results)')
    for path in paths:
        root, problem = _parse(path)
        # rostest writes a summary file per launch (rostest-*.xml) besides the test's own results
        # (rosunit-*.xml), which hold the real cases: count cases from the latter, and count a failed
        # rostest only when its own results do not already show the failure (it crashed or timed out).
        if path.name.startswith('rostest-'):
            named = _results_named_in(path)
            missing = [p.name for p in named if not p.exists()]
            if missing:
                tally.fail(f'{path.name}: its test wrote no results ({", ".join(missing)})')
            elif _has_failure(root) and not any(_has_failure(_parse(p)[0]) for p in named):
                tally.fail(f'{path.name}: the rostest itself failed (see that file)')
            continue
        if root is None:
            tally.fail(f'{path.name}: unreadable ({problem})')
            continue
        for case in root.iter('testcase'):
            name = f"{path.name}: {case.get('classname', '')}.{case.get('name', '')}"
            if case.find('failure') is not None or case.find('error') is not None:
                tally.fail(name)
            elif case.find('skipped') is not None:
                tally.skipped += 1
            else:
                tally.passed += 1
    return tally


def write_failure(path, suite, case, message):
    """Writes a JUnit file with one failed case: how run_tests.sh records a runner that ended without results."""
    suite_el = ET.Element('testsuite', name=suite, tests='1', failures='1', errors='0')
    case_el = ET.SubElement(suite_el, 'testcase', classname=suite, name=case)
    ET.SubElement(case_el, 'failure', message=message).text = message
    pathlib.Path(path).parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(suite_el).write(path, encoding='utf-8', xml_declaration=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('folder', nargs='?', default='build/.ws/build/test_results')
    ap.add_argument('--expect-from', metavar='ROOT', help='the package tree whose tests must all have results')
    ap.add_argument('--record-failure', nargs=3, metavar=('FILE', 'CASE', 'MESSAGE'),
                    help='only write FILE (JUnit) with one failed CASE saying MESSAGE, then exit 0')
    args = ap.parse_args(argv)
    if args.record_failure:
        write_failure(*args.record_failure[:1], 'run_tests', *args.record_failure[1:])
        return 0
    tally = count(args.folder, expected_results(args.expect_from) if args.expect_from else ())
    for f in tally.failures:
        print(f'FAILED {f}')
    if tally.passed + tally.failed == 0:
        print('no test ran')
    print(tally.line())
    return 1 if tally.failed or tally.passed == 0 else 0


if __name__ == '__main__':
    sys.exit(main())
