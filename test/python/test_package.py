"""Package-level checks: rosdep resolves and finds every dependency, catkin_lint -W2 is clean, static roswtf runs
clean in the make environment, the generated message modules import, and the ConfidenceTable the learner node
publishes keeps the message's contract."""
import glob
import io
import os
import shutil
import socket
import subprocess
import types

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope='module')
def rosdep_home(tmp_path_factory):
    """A rosdep database as the README (As an installed ROS package) has the user set it up, offline: the system's
    local sources (Debian's /usr/share/python3-rosdep2/debian.yaml, the ROS packages) and the package's
    rosdep/gesture_learning.yaml (the system libraries and Python modules). `rosdep update` also reads the rosdistro index, on GitHub: an empty local
    one stands in. Returns the environment to run rosdep, catkin_lint and roswtf with (HOME too: roswtf looks for
    the database in ~/.ros, whatever ROS_HOME says)."""
    if shutil.which('rosdep') is None:
        pytest.skip('rosdep is not installed (python3-rosdep2; make setup installs it)')
    tmp = tmp_path_factory.mktemp('rosdep')
    sources = tmp / 'sources.list.d'
    sources.mkdir()
    system = [line for f in sorted(glob.glob('/etc/ros/rosdep/sources.list.d/*.list'))
              for line in open(f).read().splitlines() if line.split()[1:2] and line.split()[1].startswith('file://')]
    (sources / '10-system-local.list').write_text('\n'.join(system) + '\n')
    (sources / '30-gesture_learning.list').write_text(f'yaml file://{ROOT}/rosdep/gesture_learning.yaml\n')
    index = tmp / 'index-v4.yaml'
    index.write_text('%YAML 1.1\n---\ntype: index\nversion: 4\ndistributions: {}\n')
    home = tmp / 'home'
    env = dict(os.environ, HOME=str(home), ROS_HOME=str(home / '.ros'), ROSDEP_SOURCE_PATH=str(sources),
               ROSDISTRO_INDEX_URL=f'file://{index}')
    p = subprocess.run(['rosdep', 'update'], env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and 'ERROR' not in p.stdout + p.stderr, p.stdout + p.stderr
    return env


def test_rosdep_resolves_and_finds_every_dependency(rosdep_home):
    """Every key of package.xml resolves on this system (Debian's rosdep data or rosdep/gesture_learning.yaml) and
    is installed: an undeclared key fails `rosdep check` with "Cannot locate rosdep definition", a missing package
    with "System dependencies have not been satisfied"."""
    p = subprocess.run(['rosdep', 'check', '--from-paths', ROOT, '--ignore-src'], env=rosdep_home,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'All system dependencies have been satisfied' in p.stdout


@pytest.mark.skipif(shutil.which('catkin_lint') is None, reason='catkin_lint is not installed')
def test_catkin_lint_reports_nothing(rosdep_home, tmp_path):
    """catkin_lint at its most pedantic level (-W2: notices too), everything an error (--strict), with the rosdep
    database, so that an unknown dependency key is reported as well. It runs on the package under its own name (a
    link): a checkout's folder may be named otherwise, which -W2 would report."""
    link = tmp_path / 'gesture_learning'
    link.symlink_to(ROOT)
    p = subprocess.run(['catkin_lint', '--strict', '-W2', str(link)], env=rosdep_home, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'cannot load rosdep database' not in p.stderr, p.stderr   # else unknown keys would go unnoticed


def _free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


@pytest.mark.skipif(shutil.which('roswtf') is None, reason='roswtf is not installed')
def test_static_roswtf_is_clean_in_the_make_environment(rosdep_home):
    """Static roswtf in the package folder, in the environment of scripts/setup/env.sh (which sets ROS_ROOT:
    without it roswtf ends in KeyError: 'ROS_ROOT'): it checks the package and finds no error and no warning. No
    master runs at the URI given (a free port), so the online checks are skipped.

    HOME holds the rosdep database (roswtf warns unless ~/.ros/rosdep has one, whatever ROS_HOME says); ROS_HOME
    stays env.sh's, without one, so that rospack does not look up the keys of every Debian ROS package through
    rosdep (thousands of lookups, minutes, each failing offline: those keys are in the rosdistro's base.yaml)."""
    env = {k: v for k, v in os.environ.items() if k != 'ROS_ROOT'}
    env['ROS_MASTER_URI'] = f'http://127.0.0.1:{_free_port()}'
    script = f'source {ROOT}/scripts/setup/env.sh && export HOME={rosdep_home["HOME"]} && cd {ROOT} && roswtf'
    p = subprocess.run(['bash', '-c', script], env=env, capture_output=True, text=True, timeout=300)
    out = p.stdout + p.stderr
    assert p.returncode == 0 and 'Traceback' not in out, out
    assert 'Package: gesture_learning' in out, out
    summary = out.split('Static checks summary:', 1)[-1].split('=' * 20, 1)[0]
    assert 'No errors or warnings' in summary, out
    assert "package 'gesture_learning'" not in out, out


def test_message_contracts_import():
    msg = pytest.importorskip('gesture_learning.msg')
    srv = pytest.importorskip('gesture_learning.srv')
    for name in ['FeatureGraph', 'GestureSegment', 'GestureClassification', 'FeedbackLight', 'ConfidenceTable',
                 'PrimitiveEvent', 'LedState', 'CopyStats', 'ExecutePrimitiveAction', 'ExecutePrimitiveGoal']:
        assert hasattr(msg, name), name
    assert hasattr(srv, 'SetLeds')


def test_the_learner_publishes_the_table_as_msg_says(tmp_path, monkeypatch):
    """msg/ConfidenceTable.msg: values row-major, len(gestures) * len(reactions) of them; best one per row (-1 when
    undecided); updates. Checked on what LearnerBridge.publish (the learner node's only writer of the message) sends,
    after a serialisation round trip, for a table with more gestures than reactions, so a transposed or truncated
    table shows."""
    msg = pytest.importorskip('gesture_learning.msg')
    import numpy as np
    import rospy
    from gesture_learning.learning.session import LearnerSession
    from gesture_learning.ros.learner_bridge import LearnerBridge
    cfg = {'gestures': ['hit', 'hug', 'wave'], 'reactions': ['evade', 'hug_back'],
           'learner': {'kind': 'confidence_table', 'seed': 1}}
    session = LearnerSession(cfg, 'test config', state_path=str(tmp_path / 'state.json'))
    for row, reaction, green in ((0, 0, True), (2, 1, True), (2, 0, False)):     # c = 1: +-1 per update
        session.learner.update(np.array([row]), np.array([reaction]), np.array([green]))
    bridge = LearnerBridge.__new__(LearnerBridge)     # no node: only what publish() uses
    bridge.session = session
    sent = []
    bridge.table_pub = types.SimpleNamespace(publish=sent.append)
    bridge.marker_pub = types.SimpleNamespace(publish=lambda markers: None)
    bridge.markers = lambda values, best: None
    monkeypatch.setattr(rospy.Time, 'now', staticmethod(lambda: rospy.Time(12, 5)))
    bridge.publish()
    (table,) = sent
    buf = io.BytesIO()
    table.serialize(buf)
    back = msg.ConfidenceTable()
    back.deserialize(buf.getvalue())
    assert back.header.stamp == rospy.Time(12, 5)
    assert (back.learner, back.gestures, back.reactions) == ('confidence_table', cfg['gestures'], cfg['reactions'])
    # hit: evade green -> [1, -1]; hug: untouched; wave: hug_back green, then evade red -> [-1 - 1, 1 + 1]
    assert list(back.values) == [1.0, -1.0, 0.0, 0.0, -2.0, 2.0]
    assert list(back.best) == [0, -1, 1]
    assert back.updates == 3
