"""Live tuning (issue #25): the dynamic_reconfigure entries come from the settings' one declaration, the learner
applies a change in place, and the run health speaks /diagnostics levels."""
import math

import pytest

from gesture_learning import settings as gs
from gesture_learning import tuning
from gesture_learning.experiment.health import ERROR, OK, WARN, RunHealth
from gesture_learning.learning.session import ConfigError, LearnerSession
from gesture_learning.learning.settings import LEARNING

CFG = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back'],
       'learner': {'kind': 'bayes', 'seed': 3}}


class FakeGroup:
    def __init__(self, name):
        self.name, self.params = name, []

    def add(self, name, type, level, description, default, edit_method='', **bounds):
        self.params.append(dict(name=name, type=type, level=level, description=description, default=default,
                                edit_method=edit_method, **bounds))


class FakeGenerator:
    """What add_to_generator calls of dynamic_reconfigure's ParameterGenerator."""

    def __init__(self):
        self.groups = {}

    def add_group(self, name):
        return self.groups.setdefault(name, FakeGroup(name))

    def const(self, name, type, value, descr):
        return {'name': name, 'type': type, 'value': value}

    def enum(self, consts, descr):
        return repr({'enum': consts, 'enum_description': descr})


def test_the_learner_entries_are_its_live_declarations():
    decls = tuning.declarations(LEARNING)
    assert {d['key'] for d in decls} == {s.key for s in LEARNING.settings if s.live}
    gen = FakeGenerator()
    tuning.add_to_generator(gen, decls)
    params = {p['name']: p for g in gen.groups.values() for p in g.params}
    assert set(gen.groups) == {'learner', 'node'}
    hazard = params['learner_bayes_hazard']
    assert hazard['default'] == LEARNING.default('learner.bayes.hazard')
    assert hazard['min'] == 0.0 and hazard['max'] < 1.0 and hazard['max'] == math.nextafter(1.0, 0)  # [0, 1)
    assert params['learner_thompson_discount']['min'] > 0                                         # (0, 1]
    assert "'greedy'" in params['learner_bayes_policy']['edit_method']
    assert all('"' not in p['description'] and "'" not in p['description'] for p in params.values())


def test_a_non_scalar_setting_cannot_be_live_and_names_must_not_clash():
    bad = gs.Group('x', [gs.Setting('a.b', 'texts', [], live=True)])
    with pytest.raises(ValueError, match="'a.b'"):
        tuning.declarations(bad)
    clash = gs.Group('x', [gs.Setting('a.b', 'int', 0, live=True), gs.Setting('a_b', 'int', 0, live=True)])
    with pytest.raises(ValueError, match='a_b'):
        tuning.add_to_generator(FakeGenerator(), tuning.declarations(clash))


def test_changes_and_config_of_map_names_to_keys():
    decls = tuning.declarations(LEARNING)
    current = LEARNING.defaults()
    config = tuning.config_of(decls, current)
    assert config['node_min_light_confidence'] == LEARNING.default('node.min_light_confidence')
    config['node_min_light_confidence'] = 0.9
    assert tuning.changes(decls, config, current) == {'node.min_light_confidence': 0.9}


def test_session_retune_changes_the_running_learner(tmp_path):
    s = LearnerSession(CFG, state_path=str(tmp_path / 'state.json'))
    s.react('hit')
    s.feedback(True)
    s.retune({'learner.bayes.policy': 'thompson', 'node.min_light_confidence': 0.8}, 'test')
    assert s.learner.policy == 'thompson' and s.learner.params()['policy'] == 'thompson'
    assert s.learner.updates == 1                       # its state is kept
    assert s.settings['node']['min_light_confidence'] == 0.8
    with pytest.raises(ConfigError, match="'learner.seed'"):
        s.retune({'learner.seed': 4}, 'test')           # not live
    with pytest.raises(ConfigError, match="'learner.bayes.policy'"):
        s.retune({'learner.bayes.policy': 'random', 'learner.bayes.hazard': 0.1}, 'test')
    assert s.learner.hazard == LEARNING.default('learner.bayes.hazard')   # nothing of a refused change


def test_the_servers_parameters_are_no_settings(tmp_path):
    """A node's parameters include ~tuning (the dynamic_reconfigure server's copy, of this or an earlier run):
    every reader of the learner's parameters skips it."""
    cfg = {**CFG, tuning.TUNING_NAMESPACE: {'learner_bayes_policy': 'thompson'}}
    s = LearnerSession(cfg, state_path=str(tmp_path / 'state.json'))
    assert s.learner.policy == LEARNING.default('learner.bayes.policy')
    with pytest.raises(ConfigError, match="'tunings'"):
        LearnerSession({**CFG, 'tunings': {}}, state_path=str(tmp_path / 'state.json'))


def test_health_statuses_speak_diagnostic_levels():
    h = RunHealth(['learner', 'demonstrator'], silence_s=2.0, interaction_timeout_s=10.0)
    st = h.statuses(0.0)
    assert st['run'][0] == st['learner'][0] == st['demonstrator'][0] == OK
    h.learner_table(0.0, 0)
    h.learner_table(1.0, 1)
    h.learner_table(2.0, 1)            # a restart that resumed
    assert h.statuses(2.0)['learner'][0] == WARN and h.statuses(2.0)['learner'][2]['restarts'] == '1'
    h.learner_table(3.0, 0)            # one that lost the table
    assert h.statuses(3.0)['learner'][0] == ERROR
    for r in ('learner', 'demonstrator'):
        h.perception_alive(r, 4.0)
    assert h.interaction_overdue(20.0)
    demo = h.statuses(20.0)['demonstrator']
    assert demo[0] == ERROR and 'stuck' in demo[1]
    assert h.statuses(20.0)['run'][0] == ERROR
    h.classification('learner', 21.0, False, 'x.yaml: bad')
    assert h.statuses(21.0)['recognition of learner'][0] == WARN
