#!/usr/bin/python3
"""Counts every test case in the JUnit XML files under a folder (gtest, rostest, pytest) and prints one line
'N passed, N failed' (', N skipped' when any were skipped). Exits 1 when any failed or none ran."""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET


def _has_failure(path):
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return True
    return any(c.find('failure') is not None or c.find('error') is not None for c in root.iter('testcase'))


def _results_named_in(rostest_xml):
    text = pathlib.Path(rostest_xml).read_text(errors='replace')
    return [pathlib.Path(p) for p in re.findall(r'results are in \[([^\]]+)\]', text) if pathlib.Path(p).exists()]


def count(folder):
    passed = failed = skipped = 0
    failures = []
    for path in sorted(pathlib.Path(folder).rglob('*.xml')):
        # rostest writes a summary file per launch (rostest-*.xml) besides the test's own results
        # (rosunit-*.xml), which hold the real cases: count cases from the latter, and count a failed
        # rostest only when its own results do not already show the failure (e.g. it crashed or timed out).
        if path.name.startswith('rostest-'):
            if _has_failure(path) and not any(_has_failure(p) for p in _results_named_in(path)):
                failed += 1
                failures.append(f'{path.name}: the rostest itself failed (see that file)')
            continue
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed += 1
            failures.append(f'{path.name}: unreadable ({e})')
            continue
        for case in root.iter('testcase'):
            name = f"{path.name}: {case.get('classname', '')}.{case.get('name', '')}"
            if case.find('failure') is not None or case.find('error') is not None:
                failed += 1
                failures.append(name)
            elif case.find('skipped') is not None:
                skipped += 1
            else:
                passed += 1
    return passed, failed, skipped, failures


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else 'build/ws/build/test_results'
    passed, failed, skipped, failures = count(folder)
    for f in failures:
        print(f'FAILED {f}')
    line = f'{passed} passed, {failed} failed'
    if skipped:
        line += f', {skipped} skipped'
    print(line)
    sys.exit(1 if failed or passed == 0 else 0)


if __name__ == '__main__':
    main()
