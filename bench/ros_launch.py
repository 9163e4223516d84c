"""Runs a roslaunch file with its own master on a free port, for benchmarks and the demo."""
import contextlib
import os
import socket
import subprocess
import time


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def launched(package: str, launch_file: str, args=(), quiet=True):
    """Starts `roslaunch package launch_file args` with a private master; yields its master URI."""
    port = free_port()
    uri = f'http://127.0.0.1:{port}'
    env = dict(os.environ, ROS_MASTER_URI=uri)
    out = subprocess.DEVNULL if quiet else None
    proc = subprocess.Popen(['roslaunch', '-p', str(port), package, launch_file, *args], env=env, stdout=out,
                            stderr=out, start_new_session=True)
    os.environ['ROS_MASTER_URI'] = uri
    try:
        yield uri
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()
        time.sleep(0.2)
