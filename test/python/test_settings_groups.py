"""The Python settings groups (gesture_learning.settings): each declared once, and every reader goes through it.

For every group: the shipped config file loads, a misspelt key and a value of the wrong type (a bool for an int,
text for a number) are refused with the file and the key named, and the docs table is the group's table
(GL_WRITE_SETTINGS_DOCS=1 rewrites the tables instead, as test_settings does for the C++ groups). The groups of
nodes without a config file (NODE_GROUPS: their ROS parameters only) the same, from parameters. Every launch
file's parameters for the Python nodes go through the same readers. A config file holds only what differs from
the declarations (a value equal to a default would be that default's second copy)."""
import glob
import os
import re

import pytest

from gesture_learning import settings
from gesture_learning.evolution import bank
from gesture_learning.experiment.settings import EXPERIMENT
from gesture_learning.learning.session import ConfigError, load_config, validate_config
from gesture_learning.learning.settings import LEARNING
from gesture_learning.recognition.settings import PERFORMER, PERFORMER_WIRING, PLAYBACK

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, 'config')
GROUPS = {'learning': (LEARNING, 'docs/LEARNING.md'), 'experiment': (EXPERIMENT, 'docs/ARCHITECTURE.md'),
          'evolution': (bank.EVOLUTION, 'docs/EVOLUTION.md')}
NODE_GROUPS = {'performer': (PERFORMER, 'docs/RECOGNITION.md'), 'playback': (PLAYBACK, 'docs/RECOGNITION.md')}
WRONG = {'bool': 1, 'int': True, 'float': 'abc', 'float_or_null': True, 'text': 3, 'texts': 'abc', 'ints': [True],
         'point': [1.0, 'x', 2.0], 'mapping': [1]}   # a value of another type for each type
GESTURE_SET = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back']}


def read_learning(path):
    return load_config(path)


def read_experiment(path):
    return EXPERIMENT.read(settings.load_yaml(path, rosparam=True), path)


def read_evolution(path):
    return bank.load_settings(path)


READERS = {'learning': read_learning, 'experiment': read_experiment, 'evolution': read_evolution}


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    if name == 'evolution.yaml':   # neat_config is relative to the settings file
        (tmp_path / 'cppn_neat.ini').write_text(open(os.path.join(CONFIG, 'cppn_neat.ini')).read())
    return str(p)


def _shipped(group):  # the shipped file's text
    return open(os.path.join(CONFIG, f'{group}.yaml')).read()


@pytest.mark.parametrize('group', sorted(GROUPS))
def test_shipped_file_loads_with_every_value_as_declared(group):
    s = READERS[group](os.path.join(CONFIG, f'{group}.yaml'))
    for st in GROUPS[group][0].settings:
        settings.get(s, st.key)   # every key is there, defaults filled in


@pytest.mark.parametrize('group', sorted(GROUPS))
def test_every_key_misspelt_or_mistyped_is_refused(group, tmp_path):
    g = GROUPS[group][0]
    for st in g.settings:
        *sections, key = st.key.split('.')
        wrong = WRONG[st.type]
        for bad_key, value, what in ((key + 'x', st.default, 'unknown field'), (key, wrong, 'field')):
            nested = value
            for part in reversed(sections + [bad_key]):
                nested = {part: nested}
            path = _write(tmp_path, f'{group}.yaml', settings.yaml_text.dump(_merge(
                settings.load_yaml(os.path.join(CONFIG, f'{group}.yaml'), rosparam=group != 'evolution'), nested)))
            full = '.'.join(sections + [bad_key])
            with pytest.raises(settings.SettingsError, match=re.escape(f"{path}: {what} '{full}'")):
                READERS[group](path)


@pytest.mark.parametrize('group', sorted(NODE_GROUPS))
def test_every_node_parameter_misspelt_or_mistyped_is_refused(group):
    g = NODE_GROUPS[group][0]
    assert g.read({}, 'params') == g.defaults()
    for st in g.settings:
        *sections, key = st.key.split('.')
        for bad_key, value, what in ((key + 'x', st.default, 'unknown field'), (key, WRONG[st.type], 'field')):
            nested = value
            for part in reversed(sections + [bad_key]):
                nested = {part: nested}
            full = '.'.join(sections + [bad_key])
            with pytest.raises(settings.SettingsError, match=re.escape(f"params: {what} '{full}'")):
                g.read(nested, 'params')


@pytest.mark.parametrize('group', sorted(GROUPS))
def test_a_config_file_holds_only_what_differs_from_the_declarations(group, tmp_path):
    g = GROUPS[group][0]
    given = settings.load_yaml(os.path.join(CONFIG, f'{group}.yaml'), rosparam=group != 'evolution') or {}
    same = [st.key for st in g.settings if _has(given, st.key) and settings.get(given, st.key) == st.default]
    assert not same, f'config/{group}.yaml repeats the declared default of {same}: leave the key out'
    # and a file of no keys at all (comments only) reads as the declarations
    path = _write(tmp_path, f'{group}.yaml', '# nothing but a comment\n')
    s = READERS[group](path)
    assert all(settings.get(s, st.key) == st.default for st in g.settings)


def _has(tree, key):
    for p in key.split('.'):
        if not isinstance(tree, dict) or p not in tree:
            return False
        tree = tree[p]
    return True


def _merge(base, over):
    out = dict(base or {})
    for k, v in over.items():
        out[k] = _merge(out.get(k), v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def test_rosparam_typing_is_kept_for_files_the_launch_files_load(tmp_path):
    # rospy reads `1e-6` (no dot) as text: the node refuses it, so the Python file reader must refuse it too
    path = _write(tmp_path, 'learning.yaml', _shipped('learning') + 'learner:\n  bayes:\n    accuracy: 8e-1\n')
    with pytest.raises(ConfigError, match=re.escape(f"{path}: field 'learner.bayes.accuracy' must be a number")):
        load_config(path)


def test_bool_for_number_and_text_for_number_in_ros_parameters():
    for node, key in (({'feedback_timeout': True}, 'node.feedback_timeout'),
                      ({'cell_size': '0.2'}, 'node.cell_size')):
        with pytest.raises(ConfigError, match=re.escape(f"params: field '{key}'")):
            validate_config(dict(GESTURE_SET, learner={'kind': 'bayes'}, node=node), 'params')
    with pytest.raises(settings.SettingsError, match=re.escape("params: field 'experiment.interactions'")):
        EXPERIMENT.read({'experiment': {'interactions': True}}, 'params')


@pytest.mark.parametrize('group', sorted(GROUPS) + sorted(NODE_GROUPS))
def test_docs_table_is_the_declared_group(group):
    g, doc = {**GROUPS, **NODE_GROUPS}[group]
    path = os.path.join(ROOT, doc)
    text = open(path).read()
    begin, end = f'<!-- settings:{group} -->\n', f'<!-- /settings:{group} -->'
    assert begin in text and end in text, f'{doc}: no settings table markers for {group}'
    a, b = text.index(begin) + len(begin), text.index(end)
    if os.environ.get('GL_WRITE_SETTINGS_DOCS') == '1':
        with open(path, 'w') as f:
            f.write(text[:a] + g.table() + text[b:])
        return
    assert text[a:b] == g.table(), \
        f'{doc}: the {group} settings table differs from the group (GL_WRITE_SETTINGS_DOCS=1 rewrites it)'


def test_every_python_config_file_goes_through_a_reader():
    readers = {'learning.yaml', 'experiment.yaml', 'evolution.yaml'}
    cpp = {'sim.yaml', 'perception.yaml', 'recognition.yaml', 'primitives.yaml'}   # test/cpp/test_settings*.cpp
    assert {os.path.basename(p) for p in glob.glob(os.path.join(CONFIG, '*.yaml'))} == readers | cpp


# -- the launch files' parameters ---------------------------------------------------------------------------------
def _node_params(launch, args=()):
    """{node type: [(node name, its private parameters as one nested mapping)]} of the package's Python nodes, as
    roslaunch would set them (its own loader: <rosparam> files typed by PyYAML, <param>s, arguments)."""
    roslaunch_config = pytest.importorskip('roslaunch.config')
    import roslaunch.core
    import rosgraph.names
    argv = [f'{k}:={v}' for k, v in args]
    import sys
    saved = sys.argv
    sys.argv = ['roslaunch'] + argv   # roslaunch's loader takes the launch arguments from the command line
    try:
        cfg = roslaunch_config.load_config_default([launch], None, assign_machines=False)
    except roslaunch.core.RLException as e:
        pytest.fail(f'{launch}: roslaunch cannot load it: {e}')
    finally:
        sys.argv = saved
    out = {}
    for node in cfg.nodes:
        if node.package != 'gesture_learning':
            continue
        private = rosgraph.names.ns_join(node.namespace, node.name) + '/'
        tree = {}
        for key, p in cfg.params.items():
            if key.startswith(private):
                settings._put(tree, key[len(private):].replace('/', '.'), p.value)
        out.setdefault(node.type, []).append((private, tree))
    return out


LAUNCHES = ([('launch/learner.launch', ())] +
            [('launch/experiment.launch', (('gesture_set', name),)) for name in ('two', 'five')] +
            [('launch/record_gestures.launch', ()), ('launch/record_gestures.launch', (('perform', 'reactions'),)),
             ('launch/playback.launch', (('bag', '/tmp/none.bag'),))] +
            [(os.path.relpath(p, ROOT), ()) for p in sorted(glob.glob(os.path.join(ROOT, 'test', 'rostest', '*.test')))
             if re.search(r'learner_node|demonstrator_node|experiment_monitor|perform_gestures|playback_monitor|'
                          r'experiment\.launch|learner\.launch|record_gestures\.launch|playback\.launch',
                          open(p).read())])


@pytest.mark.parametrize('launch,args', LAUNCHES, ids=[f'{l}{"".join(f":{v}" for _, v in a)}' for l, a in LAUNCHES])
def test_launch_file_parameters_go_through_the_readers(launch, args):
    from gesture_learning.experiment.settings import DEMONSTRATOR_WIRING, MONITOR_WIRING
    nodes = _node_params(os.path.join(ROOT, launch), args)
    assert nodes or launch.endswith('.test'), f'{launch}: no node of the package'   # a .test may start none
    for typ, ns_trees in nodes.items():
        for ns, tree in ns_trees:
            if typ == 'learner_node':
                validate_config(tree, ns)
            elif typ == 'demonstrator_node':
                EXPERIMENT.read(tree, ns, ignore=DEMONSTRATOR_WIRING)
            elif typ == 'experiment_monitor':
                EXPERIMENT.read(tree, ns, ignore=MONITOR_WIRING)
            elif typ == 'perform_gestures':
                PERFORMER.read(tree, ns, ignore=PERFORMER_WIRING)
            elif typ == 'playback_monitor':
                PLAYBACK.read(tree, ns)


def test_the_gesture_set_gives_the_rows_and_columns():
    # reactions are written once, in the gesture set; learning.yaml names none, and a set over it is what runs
    assert 'reactions' not in (settings.load_yaml(os.path.join(CONFIG, 'learning.yaml'), rosparam=True) or {})
    for name in ('two', 'five'):
        gs = os.path.join(CONFIG, 'gesture_sets', f'{name}.yaml')
        cfg = load_config(os.path.join(CONFIG, 'learning.yaml'), gs)
        assert cfg['reactions'] == settings.load_yaml(gs)['reactions']
