#!/usr/bin/python3
"""rostest: the same experiment twice, the second with a CPU hog on every core, gives the same interactions.jsonl
and the same interactions table in report.md, byte for byte. On a diff the test prints both files' differing
lines: the first interaction that differs says where the loop acted on wall-clock arrival."""
import difflib
import os
import shutil
import socket
import subprocess
import tempfile
import time
import unittest

import rospy
from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def run_experiment(folder, name, seed, interactions, timeout_s):
    """One experiment.launch with its own master; returns the run folder."""
    port = free_port()
    ros_home = os.path.join(folder, f'ros_home_{name}')
    os.makedirs(ros_home)
    env = dict(os.environ, ROS_MASTER_URI=f'http://127.0.0.1:{port}', ROS_HOME=ros_home)
    with open(os.path.join(folder, f'{name}.log'), 'w') as log:
        proc = subprocess.Popen(['roslaunch', '-p', str(port), PKG, 'experiment.launch', 'gesture_set:=two',
                                 f'seed:={seed}', f'interactions:={interactions}', f'results_dir:={folder}',
                                 f'run:={name}', f'state_file:={os.path.join(folder, name + "_state.json")}'],
                                env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 2)
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, 9)
                proc.wait()
    return os.path.join(folder, name)


def interactions_table(report):
    """The '## Interactions' section of report.md (the rest holds wall-clock figures: the real-time factor)."""
    lines = report.splitlines()
    start = lines.index('## Interactions')
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith('## ')), len(lines))
    return '\n'.join(lines[start:end])


class Hog:
    """A busy loop per core at the default niceness: the experiment competes for every core."""

    def __enter__(self):
        self.procs = [subprocess.Popen(['nice', '-n', '0', '/usr/bin/python3', '-c', 'while True: pass'])
                      for _ in range(os.cpu_count() or 2)]
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
            p.wait()


class Deterministic(unittest.TestCase):
    maxDiff = None

    def test_same_seed_same_log_with_and_without_load(self):
        n = rospy.get_param('~interactions', 4)
        seed = rospy.get_param('~seed', 3)
        folder = tempfile.mkdtemp(prefix='gl_deterministic_')
        timeout_s = 60 + 40 * n
        t0 = time.time()
        quiet = run_experiment(folder, 'quiet', seed, n, timeout_s)
        t1 = time.time()
        with Hog():
            loaded = run_experiment(folder, 'loaded', seed, n, timeout_s)
        t2 = time.time()
        print(f'[deterministic] runs took {t1 - t0:.0f} s (idle) and {t2 - t1:.0f} s (with the hog); {folder}',
              flush=True)
        texts = {}
        for which, run in (('quiet', quiet), ('loaded', loaded)):
            try:
                with open(os.path.join(run, 'interactions.jsonl')) as f:
                    jsonl = f.read()
                with open(os.path.join(run, 'report.md')) as f:
                    table = interactions_table(f.read())
            except OSError as e:
                self.fail(f'the {which} run wrote no report ({e}); its output: {folder}/{which}.log')
            texts[which] = (jsonl, table)
        jsonl, table = texts['quiet']
        self.assertEqual(len(jsonl.splitlines()), n, f'the idle run recorded {len(jsonl.splitlines())} of {n} '
                                                      f'interactions:\n{jsonl}')
        for i, what in enumerate(('interactions.jsonl', 'report.md interactions table')):
            a, b = texts['quiet'][i], texts['loaded'][i]
            diff = '\n'.join(difflib.unified_diff(a.splitlines(), b.splitlines(), 'idle', 'with a CPU hog',
                                                  lineterm=''))
            self.assertEqual(a, b, f'{what} differs between the idle and the loaded run:\n{diff}')
        shutil.rmtree(folder, ignore_errors=True)   # kept when a check failed: the runs' logs are there


if __name__ == '__main__':
    rospy.init_node('test_experiment_deterministic')
    rostest_runner.rosrun(PKG, 'experiment_deterministic', Deterministic)
