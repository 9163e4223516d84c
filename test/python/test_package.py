"""Package-level checks: catkin_lint is clean and the generated message modules import."""
import os
import shutil
import subprocess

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
    table = msg.ConfidenceTable(gestures=['hit', 'hug'], reactions=['evade', 'hug_back'], values=[1, -1, -1, 1])
    assert len(table.values) == len(table.gestures) * len(table.reactions)
