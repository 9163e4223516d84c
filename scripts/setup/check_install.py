#!/usr/bin/python3
"""make test's install-space check: the package works installed, as a user without this checkout would run it.

`catkin_make install` into a fresh prefix (a temporary folder, CMAKE_INSTALL_PREFIX), then, in a clean environment
(env -i: HOME, PATH and ROS_HOME of their own, the prefix's setup.bash and nothing else sourced, the working
directory a temporary folder), from that prefix alone:
  environment     rospack finds the package in the prefix, Python imports it from there, no path names the
                  checkout; the installed env-loader sets the same environment up;
  simulator       render_views renders both cameras with the package's own config, URDF and primitives;
  experiment      experiment.launch runs one interaction and writes its report under ROS_HOME (its default);
  evaluate_dataset  make_digits_dataset, then evaluate_dataset on a part of the digits with tiny settings;
  read_only       none of the runs wrote into the prefix (results, bags and state go to ROS_HOME or the working
                  directory; as root, permissions would not show it).
Each is one JUnit case in --junit (run_tests.sh counts it); the process exits 1 when any failed.

Beyond the clean environment, the runs get ROS_IP and ROS_MASTER_URI (network, not paths: make test runs on a
loopback of its own) and PYTHONPATH with neat-python's folder: a PyPI package (rosdep key python3-neat-python-pip),
which install_deps.sh puts in the checkout's .pydeps/ rather than into the system.

The workspace is configured for the install prefix and set back afterwards (CMAKE_INSTALL_PREFIX is a cache
variable): a configure and an install, no compilation, about a minute together."""
import argparse
import json
import os
import shlex
import socket
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


class Check:
    def __init__(self, ws, root, work):
        self.ws, self.root, self.work = ws, root, work
        self.prefix = os.path.join(work, 'prefix')
        self.home = os.path.join(work, 'home')
        self.ros_home = os.path.join(self.home, '.ros')
        self.cwd = os.path.join(work, 'cwd')
        for d in (self.home, self.cwd):
            os.makedirs(d)
        self.cases = []

    def clean_env(self, port):
        return {'HOME': self.home, 'PATH': '/usr/bin:/bin', 'ROS_HOME': self.ros_home, 'ROS_IP': '127.0.0.1',
                'ROS_MASTER_URI': f'http://127.0.0.1:{port}', 'PYTHONPATH': os.path.join(self.root, '.pydeps'),
                'LANG': 'C.UTF-8'}

    def installed(self, command, timeout, port=None):
        """COMMAND (shell text) run with only the prefix's setup.bash sourced; (exit code, output)."""
        env = self.clean_env(port or free_port())
        script = f'source {shlex.quote(os.path.join(self.prefix, "setup.bash"))} && {command}'
        try:
            p = subprocess.run(['env', '-i', *[f'{k}={v}' for k, v in env.items()], '/bin/bash', '-c', script],
                               cwd=self.cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               timeout=timeout, start_new_session=True)
            return p.returncode, p.stdout
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or '')
            return 124, out + f'\n(stopped after {timeout} s)'

    def case(self, name, fn):
        t0 = time.monotonic()
        try:
            problem = fn()
        except Exception as e:   # a check that crashed is a failed case, with the reason
            problem = f'{type(e).__name__}: {e}'
        seconds = time.monotonic() - t0
        self.cases.append((name, seconds, problem))
        print(f'[install_check] {name}: {"ok" if problem is None else "FAILED"} ({seconds:.0f} s)', flush=True)
        if problem is not None:
            print('\n'.join('    ' + line for line in problem.splitlines()[-40:]), flush=True)
        return problem is None

    # -- the cases ---------------------------------------------------------------------------------------------
    def install(self):
        # a clean environment: with the devel space sourced, the install's setup.bash would chain to it (catkin
        # records CMAKE_PREFIX_PATH at configure time), and everything would be found in the checkout again
        env = {'HOME': self.home, 'PATH': '/usr/bin:/bin', 'ROS_HOME': self.ros_home, 'LANG': 'C.UTF-8'}
        p = subprocess.run(['env', '-i', *[f'{k}={v}' for k, v in env.items()], 'nice', '-n', '10', 'catkin_make',
                            '-j2', 'install', f'-DCMAKE_INSTALL_PREFIX={self.prefix}'], cwd=self.ws,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
        if p.returncode != 0:
            return f'catkin_make install exited {p.returncode}:\n{p.stdout}'
        if not os.path.isfile(os.path.join(self.prefix, 'setup.bash')):
            return f'no setup.bash in {self.prefix}'
        return None

    def restore(self):
        """The workspace's own install prefix again (catkin_make's default), configured as build.sh does."""
        p = subprocess.run(['cmake', f'-DCMAKE_INSTALL_PREFIX={os.path.join(self.ws, "install")}', '.'],
                           cwd=os.path.join(self.ws, 'build'), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=600)
        if p.returncode != 0:
            print(f'[install_check] warning: setting the workspace back failed:\n{p.stdout[-3000:]}', flush=True)

    def environment(self):
        rc, out = self.installed(
            'rospack find gesture_learning; /usr/bin/python3 -c "import gesture_learning.msg, gesture_learning; '
            'print(gesture_learning.__file__)"; rosrun gesture_learning dataset_info --help > /dev/null && '
            'echo tools-ok; printf "%s\\n" "$ROS_PACKAGE_PATH" "$CMAKE_PREFIX_PATH" "$PYTHONPATH" "$LD_LIBRARY_PATH"',
            60)
        lines = out.splitlines()
        if rc != 0 or len(lines) < 3:
            return f'exit {rc}:\n{out}'
        share = os.path.join(self.prefix, 'share', 'gesture_learning')
        if lines[0] != share:
            return f'rospack finds gesture_learning in {lines[0]}, not in the prefix ({share})\n{out}'
        if not lines[1].startswith(self.prefix + os.sep):
            return f'Python imports gesture_learning from {lines[1]}, not from the prefix\n{out}'
        if 'tools-ok' not in lines:
            return f'rosrun did not find the C++ tools in the prefix:\n{out}'
        # the checkout's only path allowed: neat-python's .pydeps/ (see the module doc)
        pydeps = os.path.join(self.root, '.pydeps')
        leaks = [p for line in lines[3:] for p in line.split(':') if p.startswith(self.root) and p != pydeps]
        if leaks:
            return f'the installed environment names the checkout: {leaks}'
        loader = os.path.join(share, 'scripts', 'setup', 'env_loader.sh')
        p = subprocess.run(['env', '-i', f'HOME={self.home}', 'PATH=/usr/bin:/bin', loader, 'rospack', 'find',
                            'gesture_learning'], cwd=self.cwd, capture_output=True, text=True, timeout=60)
        if p.returncode != 0 or p.stdout.strip() != share:
            return f'the installed env-loader ({loader}) does not set the prefix up: {p.stdout}{p.stderr}'
        return None

    def simulator(self):
        out_dir = os.path.join(self.cwd, 'renders')
        rc, out = self.installed(f'rosrun gesture_learning render_views --primitive wave --time 1.0 --seed 1 '
                                 f'--out {shlex.quote(out_dir)}', 120)
        if rc != 0:
            return f'render_views exited {rc}:\n{out}'
        images = [f for f in os.listdir(out_dir) if f.endswith('.png')] if os.path.isdir(out_dir) else []
        if len(images) < 2:
            return f'render_views wrote {images} into {out_dir}, not both cameras:\n{out}'
        return None

    def experiment(self):
        port = free_port()
        rc, out = self.installed(f'roslaunch -p {port} gesture_learning experiment.launch interactions:=1 '
                                 'run:=install_check', 300, port)
        report = os.path.join(self.ros_home, 'gesture_learning', 'results', 'install_check', 'report.md')
        if not os.path.isfile(report):
            return f'roslaunch exited {rc} and wrote no {report}:\n{out}'
        return None

    def evaluate_dataset(self):
        data, result = os.path.join(self.cwd, 'digits'), os.path.join(self.cwd, 'digits.json')
        sets = ['bank.detectors=2', 'bank.generations=2', 'bank.descriptor_examples=20',
                'classifier.max_iterations=40', 'classifier.validation_folds=0']
        rc, out = self.installed(
            f'rosrun gesture_learning make_digits_dataset --out {shlex.quote(data)} --limit 200 && '
            f'rosrun gesture_learning evaluate_dataset --data {shlex.quote(data)} --protocol split:0.5 --seeds 1 '
            f'--workers 1 --quiet --json {shlex.quote(result)} ' + ' '.join(f'--set {s}' for s in sets), 180)
        if rc != 0:
            return f'exit {rc}:\n{out}'
        with open(result) as f:
            accuracy = json.load(f).get('accuracy_mean')
        if not isinstance(accuracy, (int, float)):
            return f'{result} has no accuracy_mean:\n{out}'
        return None

    def listing(self):
        return {os.path.join(d, f) for d, _, files in os.walk(self.prefix) for f in files}

    def write_junit(self, path):
        suite = ET.Element('testsuite', name='install_check', tests=str(len(self.cases)),
                           failures=str(sum(p is not None for _, _, p in self.cases)), errors='0')
        for name, seconds, problem in self.cases:
            case = ET.SubElement(suite, 'testcase', classname='install_check', name=name, time=f'{seconds:.1f}')
            if problem is not None:
                ET.SubElement(case, 'failure', message=problem.splitlines()[0][:200] if problem else '').text = problem
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        ET.ElementTree(suite).write(path, encoding='utf-8', xml_declaration=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--junit', required=True, help='JUnit file written')
    ap.add_argument('--keep', action='store_true', help='keep the prefix and the outputs (printed)')
    a = ap.parse_args(argv)
    ws, root = os.environ.get('GL_WS'), os.environ.get('GL_ROOT')
    if not ws or not root:
        print('check_install: source scripts/setup/env.sh first (GL_WS, GL_ROOT)', file=sys.stderr)
        return 2
    t0 = time.monotonic()
    work = tempfile.mkdtemp(prefix='gl_install_check_')
    check = Check(ws, root, work)
    try:
        installed = check.case('install', check.install)
    finally:
        check.restore()
    if installed:
        before = check.listing()
        for name in ('environment', 'simulator', 'experiment', 'evaluate_dataset'):
            check.case(name, getattr(check, name))
        check.case('read_only', lambda: (None if check.listing() == before else
                                         f'written into the prefix: {sorted(check.listing() - before)[:20]}'))
    check.write_junit(a.junit)
    print(f'[install_check] {time.monotonic() - t0:.0f} s in all' + (f'; kept {work}' if a.keep else ''), flush=True)
    if not a.keep:
        subprocess.run(['rm', '-rf', work])
    return 1 if any(p is not None for _, _, p in check.cases) else 0


if __name__ == '__main__':
    sys.exit(main())
