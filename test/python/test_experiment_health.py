"""The experiment's run health: silent perception, invalid classifications, learner restarts."""
import pytest

from gesture_learning.experiment.health import RunHealth


def test_silent_perception_is_reported_once_and_its_return_too():
    h = RunHealth(['learner', 'demonstrator'], silence_s=2.0)
    for t in (0.0, 1.0, 2.0):
        h.perception_alive('learner', t)
        h.perception_alive('demonstrator', t)
    assert h.tick(3.5) == []                  # 1.5 s: not yet
    h.perception_alive('learner', 4.0)
    problems = h.tick(4.5)                     # demonstrator silent for 2.5 s
    assert [p.what.split(' silent')[0] for p in problems] == ['perception of demonstrator']
    assert h.tick(6.0) == []                   # reported once
    back = h.perception_alive('demonstrator', 7.0)
    assert back and 'back' in back.what
    assert len(h.summary()['problems']) == 2


def test_a_robot_never_seen_is_not_called_silent():
    h = RunHealth(['learner'], silence_s=1.0)
    assert h.tick(100.0) == []


def test_invalid_classifications_are_reported_once_per_error_and_counted():
    h = RunHealth(['learner'])
    assert h.classification('learner', 1.0, True, '') is None
    first = h.classification('learner', 2.0, False, '/x/detectors.yaml: cannot read')
    assert first and '/x/detectors.yaml' in first.what
    assert h.classification('learner', 3.0, False, '/x/detectors.yaml: cannot read') is None
    assert h.classification('learner', 4.0, False, 'segment too short') is not None
    assert h.summary()['invalid_classifications'] == {'learner': 3}


def test_learner_restart_resumed_or_lost():
    h = RunHealth(['learner'])
    assert h.learner_table(0.0, 0) is None     # its first table
    assert h.learner_table(5.0, 1) is None     # an update
    assert h.learner_table(9.0, 2) is None
    resumed = h.learner_table(12.0, 2)         # published again without an update: the node started again
    assert resumed and 'resumed' in resumed.what
    lost = h.learner_table(20.0, 0)
    assert lost and 'lost' in lost.what and '2 updates before' in lost.what


def test_bad_silence_is_refused():
    with pytest.raises(ValueError, match='silence_s'):
        RunHealth(['learner'], silence_s=0)


def test_a_stall_ends_the_run_and_says_why():
    h = RunHealth(['learner', 'demonstrator'])
    p = h.stalled(42.0, 31.0)
    assert 'died' in p.what and '42.00' in p.what
    assert h.summary()['aborted'] is True


def test_an_overdue_interaction_ends_the_run_once():
    h = RunHealth(['learner', 'demonstrator'], interaction_timeout_s=120.0)
    h.perception_alive('learner', 10.0)
    assert h.interaction_overdue(500.0) is None                   # perception not up yet: nothing to wait for
    h.perception_alive('demonstrator', 20.0)                      # both up: the wait for the first starts
    h.interaction(40.0)
    assert h.interaction_overdue(150.0) is None                   # 110 s: an interaction may take that long
    p = h.interaction_overdue(161.0)
    assert p and 'no interaction for 121 s' in p.what and 'demonstrator' in p.what
    assert h.summary()['aborted'] is True
    assert h.interaction_overdue(300.0) is None                   # reported once


def test_the_wait_for_the_first_interaction_starts_when_every_perception_is_up():
    h = RunHealth(['learner', 'demonstrator'], interaction_timeout_s=120.0)
    h.perception_alive('learner', 10.0)
    h.perception_alive('demonstrator', 20.0)
    assert h.interaction_overdue(140.0) is None
    assert h.interaction_overdue(141.0) is not None


def test_bad_interaction_timeout_is_refused():
    with pytest.raises(ValueError, match='interaction_timeout_s'):
        RunHealth(['learner'], interaction_timeout_s=0)


def test_a_run_shut_down_early_says_so_unless_a_problem_said_why():
    h = RunHealth(['learner'])
    assert h.ended_early(10.0, 20, 20) is None
    p = h.ended_early(10.0, 3, 20)
    assert p and '3 of 20' in p.what and h.summary()['aborted'] is True
    stalled = RunHealth(['learner'])
    stalled.stalled(5.0, 31.0)
    assert stalled.ended_early(5.0, 3, 20) is None                # the stall already said why
