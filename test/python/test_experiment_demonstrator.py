"""The demonstrator's logic: state choice, reaction perception modes, judging, and config errors."""
import collections

import pytest

import glob
import os

from gesture_learning.experiment.demonstrator import (Demonstrator, EmotionalState, ExperimentConfigError,
                                                      load_gesture_set, parse_reaction_perception, read_states)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TWO = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'block', 'hug_back'],
       'states': {'angry': {'gesture': 'hit', 'reactions': ['evade', 'block']},
                  'happy': {'gesture': 'hug', 'reactions': ['hug_back']}}}


def gesture_set(spec, _name):
    return read_states(spec, 'two.yaml')


CONFIG = TWO


def test_gesture_set_reads_states_in_order():
    states = gesture_set(CONFIG, 'two')
    assert states == [EmotionalState('angry', 'hit', ('evade', 'block')), EmotionalState('happy', 'hug', ('hug_back',))]


@pytest.mark.parametrize('states,field', [
    ({}, "two.yaml: 'states'"),
    ({'a': {'gesture': 'hit', 'reactions': []}, 'b': {'gesture': 'hug', 'reactions': ['x']}}, 'states.a.reactions'),
    ({'a': {'reactions': ['x']}, 'b': {'gesture': 'hug', 'reactions': ['x']}}, 'states.a: needs a gesture'),
    ({'a': {'gesture': 'hit', 'reactions': ['evade']}, 'b': {'gesture': 'hit', 'reactions': ['block']}}, 'same gesture'),
    ({'a': {'gesture': 'hit', 'reactions': ['fly']}, 'b': {'gesture': 'hug', 'reactions': ['evade']}}, "not in 'reactions'"),
])
def test_bad_configs_name_the_field(states, field):
    with pytest.raises(ExperimentConfigError, match=field):
        read_states(dict(TWO, states=states), 'two.yaml')


def test_shipped_gesture_sets_are_consistent_with_the_primitives():
    import yaml
    primitives = yaml.safe_load(open(os.path.join(ROOT, 'config', 'primitives.yaml')))['primitives']
    files = sorted(glob.glob(os.path.join(ROOT, 'config', 'gesture_sets', '*.yaml')))
    assert {os.path.basename(f) for f in files} >= {'two.yaml', 'four.yaml', 'ten.yaml'}
    for f in files:
        spec = load_gesture_set(f)
        assert set(spec['gestures']) <= set(primitives), f
        assert set(spec.get('reactions', [])) <= set(primitives), f
        if 'states' in spec:
            assert [s.gesture for s in read_states(spec, f)] == spec['gestures'], f
    assert len(load_gesture_set(os.path.join(ROOT, 'config', 'gesture_sets', 'ten.yaml'))['gestures']) == 10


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
