"""The demonstrator's logic: state choice, reaction perception modes, judging, and config errors."""
import collections

import pytest

from gesture_learning.experiment.demonstrator import (Demonstrator, EmotionalState, ExperimentConfigError,
                                                      gesture_set, parse_reaction_perception)

CONFIG = {'gesture_sets': {'two': {'angry': {'gesture': 'hit', 'reactions': ['evade', 'block']},
                                   'happy': {'gesture': 'hug', 'reactions': ['hug_back']}}}}


def test_gesture_set_reads_states_in_order():
    states = gesture_set(CONFIG, 'two')
    assert states == [EmotionalState('angry', 'hit', ('evade', 'block')), EmotionalState('happy', 'hug', ('hug_back',))]


@pytest.mark.parametrize('config,field', [
    ({'gesture_sets': {}}, 'gesture_sets.two'),
    ({'gesture_sets': {'two': {'a': {'gesture': 'hit', 'reactions': []}, 'b': {'gesture': 'hug', 'reactions': ['x']}}}},
     'gesture_sets.two.a.reactions'),
    ({'gesture_sets': {'two': {'a': {'reactions': ['x']}, 'b': {'gesture': 'hug', 'reactions': ['x']}}}},
     'gesture_sets.two.a'),
    ({'gesture_sets': {'two': {'a': {'gesture': 'hit', 'reactions': ['x']},
                               'b': {'gesture': 'hit', 'reactions': ['y']}}}}, 'same gesture'),
])
def test_bad_configs_name_the_field(config, field):
    with pytest.raises(ExperimentConfigError, match=field):
        gesture_set(config, 'two')


def test_states_are_uniform_and_seeded():
    d1 = Demonstrator(gesture_set(CONFIG, 'two'), seed=5)
    d2 = Demonstrator(gesture_set(CONFIG, 'two'), seed=5)
    a = [d1.next_state().name for _ in range(2000)]
    assert a == [d2.next_state().name for _ in range(2000)]
    counts = collections.Counter(a)
    assert 900 < counts['angry'] < 1100


def test_judging_accepts_any_fitting_reaction_and_rejects_unknown():
    angry = gesture_set(CONFIG, 'two')[0]
    assert Demonstrator.is_right(angry, 'evade') and Demonstrator.is_right(angry, 'block')
    assert not Demonstrator.is_right(angry, 'hug_back')
    assert not Demonstrator.is_right(angry, None)


def test_reaction_perception_modes():
    states = gesture_set(CONFIG, 'two')
    assert Demonstrator(states, 1, 'vision').perceived_reaction('evade', 'block') == 'block'
    assert Demonstrator(states, 1, 'oracle').perceived_reaction('evade', 'block') == 'evade'
    noisy = Demonstrator(states, 1, 'noisy:0.7')
    seen = [noisy.perceived_reaction('evade', None) for _ in range(3000)]
    assert 0.66 < seen.count('evade') / len(seen) < 0.74
    assert set(seen) <= {'evade', 'block', 'hug_back'}


@pytest.mark.parametrize('spec', ['noisy:1.5', 'noisy:x', 'magic'])
def test_bad_reaction_perception_is_rejected(spec):
    with pytest.raises(ExperimentConfigError, match='reaction_perception'):
        parse_reaction_perception(spec)
