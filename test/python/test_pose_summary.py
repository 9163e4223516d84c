"""The pose summary (gesture_learning.pose_summary) against hand-computed numbers; the same cases as the C++ gtest
test/cpp/test_pose_summary.cpp, so both sides are held to one definition."""
import numpy as np
import pytest

from gesture_learning import pose_summary as ps

LEFT_HAND = 6   # columns 18 (present), 19 (x), 20 (y)


def rows(n):
    return np.zeros((n, 34), dtype=np.float32)


def put(m, row, kind, x, y):
    m[row, 3 * kind:3 * kind + 3] = (1.0, x, y)


def test_means_of_present_frames_per_bin():
    m = rows(4)
    put(m, 0, LEFT_HAND, 1, 2)
    put(m, 1, LEFT_HAND, 3, 4)        # bin 0 = frames 0, 1: mean (2, 3)
    put(m, 3, LEFT_HAND, -1, 0.5)     # bin 1 = frames 2, 3: only frame 3 present
    s = ps.summarise(m, {'time_bins': 2, 'vertices': ['left_hand', 'right_hand']})
    np.testing.assert_array_equal(s, [2, 3, 0, 0, -1, 0.5, 0, 0])   # right hand never present: (0, 0)


def test_spreads_follow_the_means_in_the_same_order():
    m = rows(4)
    put(m, 0, LEFT_HAND, 1, 2)
    put(m, 1, LEFT_HAND, 3, 4)        # bin 0: x in {1, 3}, y in {2, 4}: population std 1 and 1
    put(m, 3, LEFT_HAND, -1, 0.5)     # bin 1: one frame: std 0
    settings = {'time_bins': 2, 'vertices': ['left_hand', 'right_hand'], 'spread': True}
    assert ps.size(settings) == 16
    np.testing.assert_array_equal(ps.summarise(m, settings), [2, 3, 0, 0, -1, 0.5, 0, 0] + [1, 1, 0, 0, 0, 0, 0, 0])
    # Models written before `spread` existed have no such field: means only.
    assert ps.check_settings({'time_bins': 2, 'vertices': ['left_hand']})['spread'] is False


def test_short_segments_repeat_frames_rather_than_leave_a_bin_empty():
    assert ps.bin_bounds(2, 3) == [(0, 1), (0, 1), (1, 2)]
    assert ps.bin_bounds(7, 3) == [(0, 2), (2, 4), (4, 7)]
    m = rows(2)
    put(m, 0, LEFT_HAND, 1, 0)
    put(m, 1, LEFT_HAND, 5, 0)
    np.testing.assert_array_equal(ps.summarise(m, {'time_bins': 3, 'vertices': ['left_hand']}), [1, 0, 1, 0, 5, 0])


def test_disabled_summary_adds_nothing():
    assert ps.size({'time_bins': 0, 'vertices': ['left_hand']}) == 0
    F = np.ones((3, 2))
    assert ps.classifier_inputs(F, None).shape == (3, 2)
    assert ps.classifier_inputs(F, np.zeros((3, 4))).shape == (3, 6)
    with pytest.raises(ps.PoseSummaryError, match='3 detector output rows but 2'):
        ps.classifier_inputs(F, np.zeros((2, 4)))


@pytest.mark.parametrize('settings, message', [
    ({'time_bins': -1}, r'time_bins: must be an integer >= 0'),
    ({'time_bins': 1.5}, r'time_bins: must be an integer'),
    ({'time_bins': 2, 'vertices': []}, r'no vertex is listed'),
    ({'time_bins': 2, 'vertices': ['detail']}, r"'detail' is not one of"),
    ({'time_bins': 2, 'vertices': ['left_hand', 'left_hand']}, r'listed twice'),
    ({'time_bins': 1, 'vertices': ['head'], 'spread': 'yes'}, r'spread: must be true or false'),
    ('three', r'expected a mapping'),
])
def test_bad_settings_name_the_field(settings, message):
    with pytest.raises(ps.PoseSummaryError, match=message):
        ps.check_settings(settings)


def test_a_sequence_that_is_not_encoded_is_refused():
    with pytest.raises(ps.PoseSummaryError, match='seq 7: expected a non-empty encoded sequence'):
        ps.summarise(np.zeros((0, 34)), {'time_bins': 1, 'vertices': ['head']}, 'seq 7')
    with pytest.raises(ps.PoseSummaryError, match='shape'):
        ps.summarise(np.zeros((4, 5)), {'time_bins': 1, 'vertices': ['head']})
