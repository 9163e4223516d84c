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
