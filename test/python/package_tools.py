"""Helpers the pytest files share (imported by name: pytest puts test/python on sys.path)."""
import contextlib
import json
import pathlib
import subprocess
import sys
import time

import pytest


def find_tool(name):
    """The package's built executable `name` as rosrun finds it (roslib.packages.find_node: the libexec folders of
    the sourced workspaces, i.e. devel/lib/gesture_learning, or an install space), never a build-folder path; None
    when it is not built or no workspace is sourced."""
    try:
        import roslib.packages
        import rospkg
    except ImportError:
        return None
    try:
        found = roslib.packages.find_node('gesture_learning', name)
    except rospkg.ResourceNotFound:
        return None
    return found[0] if found else None


def built_tool(name):
    """find_tool(name), or the calling test is skipped with the reason."""
    tool = find_tool(name)
    if tool is None:
        pytest.skip(f'{name} is not built or its workspace is not sourced (make build; source scripts/setup/env.sh)')
    return tool


@contextlib.contextmanager
def dask_cluster(log_path, wait_s, env, workers=1, threads=2, reap_s=10.0):
    """A scheduler and `workers` worker processes from distributed's dask-scheduler / dask-worker, as a user starts
    them for --scheduler ADDRESS; yields (address, seconds the scheduler took to write its address), and stops (and
    reaps) them all whatever happens, each within 2 * reap_s. The scheduler must write its address within wait_s.
    Real processes, not an in-process LocalCluster: a LocalCluster with a second Client on it hung in 3 of 11 runs
    (2026-12-17; stacks: idle worker threads, the client waiting in as_completed), and real processes are what
    users run. Their output goes to log_path."""
    log_path = pathlib.Path(log_path)
    sched_file = log_path.parent / (log_path.stem + '_scheduler.json')
    procs = []
    with open(log_path, 'w') as log:
        try:
            t0 = time.monotonic()
            procs.append(subprocess.Popen([sys.executable, '-m', 'distributed.cli.dask_scheduler', '--host',
                                           '127.0.0.1', '--port', '0', '--no-dashboard', '--scheduler-file',
                                           str(sched_file), '--idle-timeout', '600'],
                                          stdout=log, stderr=subprocess.STDOUT, env=env))
            address = None
            while address is None:
                try:                                   # written non-atomically: retry until it parses
                    address = json.loads(sched_file.read_text())['address']
                except (OSError, ValueError, KeyError):
                    if time.monotonic() - t0 > wait_s or procs[0].poll() is not None:
                        raise RuntimeError(f'dask-scheduler did not start within {wait_s:.0f} s: '
                                           f'{log_path.read_text()[-3000:]}') from None
                    time.sleep(0.2)
            started_s = time.monotonic() - t0
            for _ in range(workers):
                procs.append(subprocess.Popen([sys.executable, '-m', 'distributed.cli.dask_worker', address,
                                               '--nthreads', str(threads), '--nworkers', '1', '--no-nanny',
                                               '--no-dashboard'],
                                              stdout=log, stderr=subprocess.STDOUT, env=env))
            yield address, started_s
        finally:
            for p in reversed(procs):
                p.terminate()
            for p in procs:
                try:
                    p.wait(timeout=reap_s)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
