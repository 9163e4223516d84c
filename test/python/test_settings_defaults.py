"""Each default is written once, in its settings declaration (issue #21): no constructor or node writes it again.

- A learner constructor's parameter with a declared setting (learner.<kind>.<name>, learner.seed) defaults to the
  declared default, and every declared learner setting is a constructor parameter; a parameter with no
  declaration is one of BayesMapping.EMULATOR_ONLY (its one place is the constructor).
- The other classes a node builds from its settings (SegmentGate, RunHealth, Demonstrator, emulate_original) the
  same, parameter by parameter.
- The Python nodes (src/gesture_learning/ros, scripts/) read their private parameters through a group: no
  rospy.get_param with a default, and no `params.get(KEY, literal)` for a declared KEY."""
import ast
import glob
import inspect
import os

import pytest

from gesture_learning.evolution.bank import EVOLUTION
from gesture_learning.experiment.demonstrator import Demonstrator
from gesture_learning.experiment.health import RunHealth
from gesture_learning.experiment.settings import EXPERIMENT
from gesture_learning.learning import emulator
from gesture_learning.learning.learners import LEARNERS, BayesMapping, Learner, make_learner
from gesture_learning.learning.segment_gate import SegmentGate
from gesture_learning.learning.settings import LEARNING
from gesture_learning.recognition.settings import PERFORMER, PLAYBACK

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHAPES = ('self', 'n_gestures', 'n_reactions', 'batch')
GROUPS = (LEARNING, EXPERIMENT, EVOLUTION, PERFORMER, PLAYBACK)


def _same(value, declared):
    return value == declared and type(value) is type(declared)


def _defaults(fn):
    return {n: p.default for n, p in inspect.signature(fn).parameters.items()}


def _learner_key(kind, name):
    return 'learner.seed' if name == 'seed' else f'learner.{kind}.{name}'


@pytest.mark.parametrize('kind', sorted(LEARNERS))
def test_learner_constructor_defaults_are_the_declared_defaults(kind):
    cls = LEARNERS[kind]
    params = _defaults(cls.__init__)
    declared = {k.rsplit('.', 1)[1] for k in LEARNING.by_key if k.startswith(f'learner.{kind}.')}
    assert declared <= set(params), f'{cls.__name__} takes no {sorted(declared - set(params))}: the node passes it'
    for name, default in params.items():
        if name in SHAPES:
            continue
        key = _learner_key(kind, name)
        if key not in LEARNING.by_key:
            assert name in getattr(cls, 'EMULATOR_ONLY', ()), \
                f'{cls.__name__}({name}=...) has no declaration in learning/settings.py and is not EMULATOR_ONLY'
            continue
        if default is not inspect.Parameter.empty:
            assert _same(default, LEARNING.default(key)), \
                f'{cls.__name__}({name}={default!r}) but {key} is declared {LEARNING.default(key)!r}'


def test_the_base_learner_and_the_factory_seed_is_the_declared_one():
    for fn in (Learner.__init__, make_learner):
        assert _same(_defaults(fn)['seed'], LEARNING.default('learner.seed')), fn.__qualname__


def test_a_learner_built_without_settings_is_the_one_the_node_builds_from_none():
    # what `learning.yaml` with no keys gives the node (LEARNING.read fills every declared key)
    cfg = LEARNING.read({}, 'test')['learner']
    for kind in sorted(LEARNERS):
        assert make_learner(kind, 3, 3).params() == make_learner(kind, 3, 3, **cfg[kind]).params(), kind
    assert BayesMapping.EMULATOR_ONLY == ('confusion', 'top_two_beta', 'use_probabilities')


# (callable, {parameter: (group, key)}): the classes the nodes build from their settings
OTHERS = [
    (SegmentGate.__init__, {'ego_motion_settle': (LEARNING, 'node.ego_motion_settle'),
                            'light_settle': (LEARNING, 'node.light_settle')}),
    (RunHealth.__init__, {'silence_s': (EXPERIMENT, 'silence_s'),
                          'interaction_timeout_s': (EXPERIMENT, 'interaction_timeout_s')}),
    (Demonstrator.__init__, {'reaction_perception': (EXPERIMENT, 'experiment.reaction_perception'),
                             'seed': (EXPERIMENT, 'experiment.seed')}),
    (emulator.emulate_original, {'c': (LEARNING, 'learner.confidence_table.c')}),
]


@pytest.mark.parametrize('fn,keys', OTHERS, ids=[f.__qualname__ for f, _ in OTHERS])
def test_other_constructor_defaults_are_the_declared_defaults(fn, keys):
    params = _defaults(fn)
    for name, (group, key) in keys.items():
        default = params[name]
        if default is not inspect.Parameter.empty:
            assert _same(default, group.default(key)), \
                f'{fn.__qualname__}({name}={default!r}) but {group.name}:{key} is declared {group.default(key)!r}'


def _node_sources():
    out = sorted(glob.glob(os.path.join(ROOT, 'src', 'gesture_learning', 'ros', '*.py')))
    for p in sorted(glob.glob(os.path.join(ROOT, 'scripts', '*'))):
        if os.path.isfile(p):
            with open(p, errors='replace') as f:
                if f.readline().startswith('#!/usr/bin/python'):
                    out.append(p)
    return out


def literal_defaults(path):
    """[(line, text)] of every parameter read with a literal default of a declared setting, or with get_param's
    default, in one Python file."""
    leaves = {st.key.rsplit('.', 1)[-1] for g in GROUPS for st in g.settings} | \
        {st.key for g in GROUPS for st in g.settings}
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    found = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
            continue
        name = node.args[0].value if node.args and isinstance(node.args[0], ast.Constant) else None
        if node.func.attr == 'get_param' and (len(node.args) > 1 or node.keywords) and name != '~':   # '~': all
            found.append((node.lineno, f'get_param({name!r}, ...)'))
        elif node.func.attr == 'get' and len(node.args) > 1 and isinstance(name, str):
            try:
                ast.literal_eval(node.args[1])
            except ValueError:
                continue
            if name.lstrip('~').replace('/', '.') in leaves:
                found.append((node.lineno, f'.get({name!r}, {ast.unparse(node.args[1])})'))
    return found


@pytest.mark.parametrize('path', _node_sources(), ids=lambda p: os.path.relpath(p, ROOT))
def test_no_node_writes_a_default_again(path):
    found = literal_defaults(path)
    assert not found, (f'{os.path.relpath(path, ROOT)} reads parameters with defaults of its own: {found}; read them '
                       'through the settings group (Group.read), whose declaration is their one default')


def test_the_node_check_finds_a_literal_default(tmp_path):
    p = tmp_path / 'node.py'
    p.write_text("import rospy\np = rospy.get_param('~')\nx = p.get('primitive_overrun_s', 5.0)\n"
                 "y = rospy.get_param('~idle_s', 4.0)\nz = p.get('learner_robot', 'learner')\n")
    assert [line for line, _ in literal_defaults(str(p))] == [3, 4]   # wiring (not declared) is the node's own


def test_python_mirrors_of_cpp_defaults_equal_the_cpp_declarations():
    """The few C++-declared defaults the Python side needs as a number (it cannot include the C++ declaration) must
    equal it, as the generated table in docs/ (drift-tested against the C++ group by test_settings) states it."""
    import re
    from gesture_learning.baselines import DEFAULT_BAND_FRACTION
    with open(os.path.join(ROOT, 'docs', 'RECOGNITION.md'), encoding='utf-8') as f:
        row = re.search(r'^\| `dtw/band_fraction` \| double \| `([^`]+)` \|', f.read(), re.M)
    assert row, 'docs/RECOGNITION.md has no settings row for dtw/band_fraction'
    assert float(row.group(1)) == DEFAULT_BAND_FRACTION, \
        f'baselines.DEFAULT_BAND_FRACTION {DEFAULT_BAND_FRACTION} != the C++ declaration {row.group(1)}'
