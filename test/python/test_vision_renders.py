"""The render helper used to train and evaluate the NAO detector: primitive durations as the simulator computes
them (last waypoint + return, default return 1 s, times the time scale)."""
import pytest
import yaml

from gesture_learning.vision.renders import primitive_duration


def test_durations_follow_the_primitive_file(tmp_path):
    lib = {'time_scale': 2.0, 'primitives': {
        'a': {'return': 0.5, 'tracks': [{'waypoints': [{'t': 0.4}, {'t': 1.0}]}, {'waypoints': [{'t': 1.5}]}]},
        'b': {'tracks': [{'waypoints': [{'t': 1.4}]}]}}}
    path = tmp_path / 'primitives.yaml'
    path.write_text(yaml.safe_dump(lib))
    assert primitive_duration('a', str(path)) == pytest.approx((1.5 + 0.5) * 2.0)
    assert primitive_duration('b', str(path)) == pytest.approx((1.4 + 1.0) * 2.0)  # default return: 1 s
    with pytest.raises(KeyError, match='no primitive'):
        primitive_duration('c', str(path))


def test_the_package_primitives_have_durations():
    assert primitive_duration('hit') > 1.0
