"""Package-level checks: catkin_lint is clean, the generated message modules import, and the ConfidenceTable the
learner node publishes keeps the message's contract."""
import io
import os
import shutil
import subprocess
import types

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.skipif(shutil.which('catkin_lint') is None, reason='catkin_lint is not installed')
def test_catkin_lint_reports_no_errors():
    result = subprocess.run(['catkin_lint', '--strict', '-W1', ROOT], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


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
