#!/usr/bin/python3
"""Runs every benchmark of the package in turn; each merges its metrics into bench/results.json."""
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# (script, arguments); each one exits non-zero when it could not measure.
BENCHMARKS = [
    ('zero_copy.py', ['--seconds', '5']),
    ('sim.py', []),
    ('perception.py', []),
    ('recognition.py', []),
    ('evolution.py', ['--seconds', '2']),
    ('learning.py', []),
    ('experiment.py', ['--seeds', '10']),
    # the 5-gesture loop: too long for CI (about 25 minutes)
    ('experiment.py', ['--gesture-set', 'five', '--seeds', '10', '--interactions', '40', '--within', '40']),
]


def main():
    failed = []
    for script, args in BENCHMARKS:
        t0 = time.time()
        print(f'[bench] {script} {" ".join(args)}', flush=True)
        rc = subprocess.call([sys.executable, os.path.join(HERE, script), *args])
        print(f'[bench] {script}: {"ok" if rc == 0 else "FAILED"} in {time.time() - t0:.0f} s', flush=True)
        if rc:
            failed.append(script)
    print(f'[bench] results in {os.path.join(HERE, "results.json")}')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
