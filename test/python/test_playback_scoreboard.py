"""Scoreboard of playback_monitor: a classification belongs to the performer's execution it overlaps most."""
import math

from gesture_learning.recognition.playback import Scoreboard


def test_overlap_decides_truth_and_accuracy():
    b = Scoreboard(performer='demonstrator')
    b.add_event('demonstrator', 'hit', True, 1.0, 1)
    b.add_event('demonstrator', 'hit', False, 2.0, 1)
    b.add_event('learner', 'evade', True, 2.0, 1)       # another robot: ignored
    b.add_event('demonstrator', 'hug', True, 3.0, 2)
    b.add_event('demonstrator', 'hug', False, 4.5, 2)
    b.add_event('demonstrator', 'hit', True, 6.0, 3)
    b.add_event('demonstrator', 'hit', False, 7.0, 3)
    assert b.add_classification(0.9, 2.4, 'hit', True) == ('hit', True)
    # overlaps hit (1.8..2.0: 0.2 s) and hug (3.0..4.4: 1.4 s): hug wins
    assert b.add_classification(1.8, 4.4, 'hit', True) == ('hug', False)
    assert b.add_classification(5.0, 5.5, 'hit', True) == (None, False)  # nothing performed: spurious
    s = b.summary()
    assert (s['segments'], s['matched'], s['spurious'], s['correct']) == (3, 2, 1, 1)
    assert math.isclose(s['accuracy'], 0.5)
    assert (s['executions'], s['missed']) == (3, 1)


def test_invalid_classification_is_never_correct():
    b = Scoreboard()
    b.add_event('demonstrator', 'hit', True, 1.0, 1)
    assert b.add_classification(1.0, 2.0, '', False, now=2.5) == ('hit', False)  # running execution counts to now


def test_recorded_classifications_are_reproduced_by_overlap_and_label():
    b = Scoreboard()
    b.add_classification(1.0, 2.0, 'hit', True)
    b.add_classification(3.1, 4.4, 'hug', True)
    b.add_classification(6.0, 7.0, '', False)
    b.add_recorded(1.05, 2.0, 'hit', True)     # same segment, same label: reproduced
    b.add_recorded(3.0, 4.5, 'hit', True)      # same segment, another label: not reproduced
    b.add_recorded(6.1, 7.0, '', False)        # invalid then and now: reproduced
    b.add_recorded(9.0, 10.0, 'hug', True)     # no played-back segment there
    assert b.reproduced() == (4, 2, 1)
    s = b.summary()
    assert (s['recorded'], s['reproduced'], s['recorded_missing']) == (4, 2, 1)


def test_a_gesture_bag_has_nothing_recorded_to_reproduce():
    b = Scoreboard()
    b.add_classification(1.0, 2.0, 'hit', True)
    assert b.reproduced() == (0, 0, 0)
