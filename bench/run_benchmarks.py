#!/usr/bin/python3
"""Runs every benchmark of the package in turn; each merges its metrics into bench/results.json.
--soak (or GL_BENCH_SOAK=1 in the environment, which `make bench` passes on) adds the soak at the end."""
import argparse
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
# Opt-in: one 500-interaction experiment that samples the memory and fds of every process. It took 26 and 34 minutes
# on this 2-core machine shared with other builds (load average 2-15), longer than all the benchmarks above together;
# a leak shows only over such a run, not in the short ones above.
SOAK = [('soak.py', ['--interactions', '500'])]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--soak', action='store_true', default=os.environ.get('GL_BENCH_SOAK', '') not in ('', '0'),
                    help='also run bench/soak.py (500 interactions; default: on when GL_BENCH_SOAK=1)')
    a = ap.parse_args()
    failed = []
    for script, args in BENCHMARKS + (SOAK if a.soak else []):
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
