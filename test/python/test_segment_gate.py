"""The learner's gate for segments that show its own motion or the other robot's light, not a gesture."""
import pytest

from gesture_learning.learning.segment_gate import SegmentGate


def test_a_segment_that_began_during_its_own_motion_is_rejected_until_the_settle_time():
    gate = SegmentGate(ego_motion_settle=0.5, light_settle=0.5)
    gate.own_motion_ended(10.0)
    assert gate.admits(10.3) == (False, 'its segment began while this robot was moving')
    assert gate.admits(10.6) == (True, '')


def test_a_segment_that_began_while_the_light_was_on_or_just_off_is_rejected():
    gate = SegmentGate(ego_motion_settle=0.5, light_settle=0.5)
    gate.light(False, 19.0)
    gate.light(True, 20.0)
    assert not gate.admits(20.5)[0]           # while lit
    gate.light(True, 21.0)                    # repeated readings change nothing
    gate.light(False, 22.0)
    ok, why = gate.admits(22.3)
    assert not ok and 'light' in why          # within the settle time after it went off
    assert gate.admits(22.6) == (True, '')    # the next gesture
    assert gate.admits(19.0) == (True, '')    # before the light (and its margin)
    assert not gate.admits(19.7)[0]           # inside the margin before the onset


def test_every_recent_light_period_counts_and_untimed_segments_pass():
    gate = SegmentGate(light_settle=0.2)
    for onset in (10.0, 20.0, 30.0):
        gate.light(True, onset)
        gate.light(False, onset + 2.0)
    assert not gate.admits(21.0)[0]
    assert gate.admits(25.0)[0]
    assert gate.admits(None) == (True, '')


def test_negative_settle_times_are_refused():
    with pytest.raises(ValueError, match='settle'):
        SegmentGate(ego_motion_settle=-1)


def test_judged_as_of_a_time_lights_seen_later_do_not_count():
    # the learner may have read the lights further than a gesture's stamp: the answer must not depend on that
    gate = SegmentGate(light_settle=0.5)
    gate.light(True, 20.0)
    gate.light(False, 22.0)
    assert not gate.admits(19.8)[0]                  # as of now: inside the margin before the onset
    assert gate.admits(19.8, at=19.9) == (True, '')  # as of 19.9 that light had not come on
    assert not gate.admits(21.0, at=21.5)[0]         # on at 21.5, its end not yet seen
    assert not gate.admits(22.3, at=23.0)[0]         # off at 22.0, within its settle time
