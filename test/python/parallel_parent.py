"""Helper of test_bad_input.py (not a test): starts evolution's local worker pool (run_tasks, 2 workers) on tasks
that print their worker's pid and then sleep, so that the test can kill -9 this parent and watch the workers."""
import os
import sys
import time

from gesture_learning.evolution import parallel


def sleepy(shared, spec):
    # one write of the whole line: two workers' print() calls interleaved on the shared pipe ('17591worker')
    os.write(sys.stdout.fileno(), f'worker {os.getpid()}\n'.encode())
    time.sleep(spec['seconds'])
    return spec['i']


if __name__ == '__main__':
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))   # the workers import sleepy from here
    import parallel_parent
    parallel.run_tasks(parallel_parent.sleepy, {'data': b'x' * 1000}, [{'i': i, 'seconds': 600} for i in range(2)],
                       workers=2, progress=False)
