"""Launch arguments that set a declared setting keep a default of their own (roslaunch needs a value to build paths,
and `roslaunch --ros-args` shows it), so that default is a copy of the declaration's. It may not drift: every
`<arg name=A default=D>` whose value goes unchanged into a node's setting (`<param name=K value="$(arg A)"/>` in the
same file) must give the value the setting declares, unless it is listed below with the reason it differs.

C++ groups (the nodelets) are read from their generated tables in docs/ (test_settings keeps those equal to the
code); Python groups from their declarations."""
import glob
import os
import re
import xml.etree.ElementTree as ET

import pytest
import yaml

from gesture_learning.experiment.settings import EXPERIMENT
from gesture_learning.learning.settings import LEARNING
from gesture_learning.recognition.settings import PERFORMER, PLAYBACK

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# nodelet type -> (doc, table name)
NODELET_TABLES = {
    'Simulator': ('SIMULATOR.md', 'simulator'),
    'Perception': ('PERCEPTION.md', 'perception'),
    'Recognition': ('RECOGNITION.md', 'recognition'),
    'TestPattern': ('PERCEPTION.md', 'test_pattern'),
    'ImageCopyCheck': ('PERCEPTION.md', 'image_copy_check'),
}
PYTHON_NODES = {'learner_node': LEARNING, 'demonstrator_node': EXPERIMENT, 'experiment_monitor': EXPERIMENT,
                'perform_gestures': PERFORMER, 'playback_monitor': PLAYBACK}

# (launch file, arg, parameter) -> why the arg's default differs from that setting's declaration on purpose.
DIFFERENT_ON_PURPOSE = {
    ('experiment.launch', 'seed', 'learner/seed'):
        'one experiment seed seeds the simulator, the demonstrator and the learner alike',
}


def _table(doc, name):
    with open(os.path.join(ROOT, 'docs', doc), encoding='utf-8') as f:
        text = f.read()
    block = re.search(rf'<!-- settings:{name} -->(.*?)<!-- /settings:{name} -->', text, re.S)
    assert block, f'docs/{doc} has no settings table {name}'
    rows = re.findall(r'^\| `([^`]+)` \| [^|]+ \| `([^`]*)` \|', block.group(1), re.M)
    return {key: yaml.safe_load(value) for key, value in rows}


def _declared(node):
    """{key as a ROS parameter path: default} of the node's settings, or None when it declares none here."""
    if node.get('pkg') == 'nodelet':
        words = (node.get('args') or '').split()
        if len(words) >= 2 and words[0] == 'load' and words[1].startswith('gesture_learning/'):
            kind = words[1].split('/', 1)[1]
            assert kind in NODELET_TABLES, f'nodelet {kind} has no settings table listed here'
            return _table(*NODELET_TABLES[kind])
        return None
    group = PYTHON_NODES.get(node.get('type')) if node.get('pkg') == 'gesture_learning' else None
    if group is None:
        return None
    return {s.key.replace('.', '/'): s.default for s in group.settings}


def _as_roslaunch_types(text):
    # <param value="..."> without type=: roslaunch gives ints, floats, bools and text as YAML 1.1 would
    value = yaml.safe_load(text) if text != '' else ''
    return '' if value is None else value


def _same(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return float(a) == float(b)
    return (a or '') == (b or '')


def _arg_params(path):
    """(arg, its default, node type, parameter key, declared default) for each param fed by one arg alone."""
    root = ET.parse(path).getroot()
    defaults = {a.get('name'): a.get('default') for a in root.iter('arg') if a.get('default') is not None}
    found = []
    for node in root.iter('node'):
        declared = _declared(node)
        if declared is None:
            continue
        for param in node.iter('param'):
            m = re.fullmatch(r'\$\(arg (\w+)\)', param.get('value') or '')
            if not m or m.group(1) not in defaults or '$(' in defaults[m.group(1)]:
                continue
            key = param.get('name').lstrip('~')
            if key in declared:
                found.append((m.group(1), defaults[m.group(1)], node.get('type'), key, declared[key]))
    return found


LAUNCH_FILES = sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch')))


def test_the_check_sees_the_launch_files_settings():
    seen = {(os.path.basename(p), a) for p in LAUNCH_FILES for a, *_ in _arg_params(p)}
    # the ones every user meets: the simulator's seed, perception's detector type, the experiment's length
    assert {('sim.launch', 'seed'), ('perception.launch', 'detector_type'),
            ('experiment.launch', 'interactions'), ('record_gestures.launch', 'trials')} <= seen, sorted(seen)


@pytest.mark.parametrize('path', LAUNCH_FILES, ids=os.path.basename)
def test_launch_argument_defaults_equal_the_declarations(path):
    wrong = []
    for arg, default, node, key, declared in _arg_params(path):
        why = DIFFERENT_ON_PURPOSE.get((os.path.basename(path), arg, key))
        if not _same(_as_roslaunch_types(default), declared) and not why:
            wrong.append(f'<arg {arg} default={default!r}> sets {node} {key}, declared default {declared!r}')
    assert not wrong, f'{os.path.basename(path)}: ' + '; '.join(wrong)


def test_a_drifted_default_is_caught(tmp_path):
    bad = tmp_path / 'bad.launch'
    bad.write_text('<launch><arg name="seed" default="7"/><node pkg="nodelet" type="nodelet" name="simulator" '
                   'args="load gesture_learning/Simulator m"><param name="seed" value="$(arg seed)"/></node></launch>')
    (arg, default, _, key, declared), = _arg_params(str(bad))
    assert (arg, key) == ('seed', 'seed') and not _same(_as_roslaunch_types(default), declared)
