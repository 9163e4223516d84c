"""Bad input to the Python readers and tools (issue #20): each case is the input a review found, and the test
asserts the clear error (naming the file, field or key) that replaced the traceback, crash, hang or silent harm."""
import os
import subprocess
import sys

import numpy as np
import pytest

from gesture_learning import datasets
from gesture_learning.learning.persistence import (CorruptStateError, StatePathError, StateSaveError, StateStore,
                                                   load_state, save_state)
from gesture_learning.learning.session import LearnerSession

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CFG = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back'], 'learner': {'kind': 'confidence_table'}}


def _saved_state(path, **changes):
    """A state file with a valid checksum, as a real session wrote it, with payload fields replaced."""
    s = LearnerSession(CFG, state_path=path)
    s.react('hit')
    s.feedback(True)
    payload = s._payload()
    payload.update(changes)
    save_state(path, payload)
    return payload


# -- 1. a checksummed state whose learner is not a learner state ----------------------------------------------
@pytest.mark.parametrize('learner', [[], None, 'confidence_table', 7, {'kind': 'confidence_table', 'n_gestures': 2,
                                                                         'n_reactions': 2, 'batch': 1}])
def test_state_with_valid_checksum_but_no_learner_mapping_is_set_aside(tmp_path, learner):
    p = str(tmp_path / 'state.json')
    _saved_state(p, learner=learner)
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume()
    assert len(s.problems) == 1 and 'does not fit the configured learner' in s.problems[0]
    assert p in s.problems[0] and 'moved it to' in s.problems[0]
    aside = [n for n in os.listdir(tmp_path) if n.startswith('state.json.mismatch-')]
    assert len(aside) == 1 and not os.path.exists(p)
    assert s.learner.updates == 0


@pytest.mark.parametrize('field,value', [
    ('counts', [1, 2]), ('counts', {'dtype': 'object', 'shape': [1, 2, 2], 'data': [1, 2, 3, 4]}),
    ('counts', {'dtype': 'int64', 'shape': [1, 2, 2], 'data': ['a', 2, 3, 4]}),
    ('counts', {'dtype': 'int64', 'shape': [1, 2, 2], 'data': [10 ** 30, 2, 3, 4]}),
    ('updates', 'abc'), ('updates', -1), ('updates', 1e308), ('rng', []), ('rng', {'bit_generator': 'PCG64'}),
    ('rng', {'bit_generator': 'PCG64', 'state': {'state': 10 ** 50, 'inc': 1}, 'has_uint32': 0, 'uinteger': 0})])
def test_state_with_bad_learner_fields_is_set_aside(tmp_path, field, value):
    p = str(tmp_path / 'state.json')
    s0 = LearnerSession(CFG, state_path=p)
    s0.react('hit')
    s0.feedback(True)
    payload = s0._payload()
    payload['learner'][field] = value
    save_state(p, payload)
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume()
    assert field in s.problems[0] and 'moved it to' in s.problems[0]


def test_state_with_bad_last_feedback_is_set_aside(tmp_path):
    p = str(tmp_path / 'state.json')
    _saved_state(p, last_feedback='green')
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume() and 'last_feedback' in s.problems[0]


# -- 2. a state file that is not text, or a folder; a save that fails ------------------------------------------
@pytest.mark.parametrize('raw', [b'\xff\xfe\x00binary', b'{"format": "\xe9"}', bytes(range(256)),
                                 b'[' * 100_000], ids=['binary', 'latin1', 'all_bytes', 'nested_100k'])
def test_state_file_that_is_not_utf8_json_is_set_aside_unchanged(tmp_path, raw):
    p = str(tmp_path / 'state.json')
    with open(p, 'wb') as f:
        f.write(raw)
    with pytest.raises(CorruptStateError, match='state.json'):
        load_state(p)
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume()
    assert 'moved it to' in s.problems[0] and p in s.problems[0]
    aside = [n for n in os.listdir(tmp_path) if n.startswith('state.json.corrupt-')]
    assert len(aside) == 1
    assert open(tmp_path / aside[0], 'rb').read() == raw, 'nothing stored is lost'
    s.react('hit')
    s.feedback(True)   # and saving works again
    assert load_state(p)['learner']['updates'] == 1


def test_folder_at_state_path_is_reported_left_alone_and_saves_refused(tmp_path):
    p = tmp_path / 'state.json'
    p.mkdir()
    (p / 'keep.txt').write_text('mine')
    with pytest.raises(StatePathError, match='is a folder'):
        load_state(str(p))
    s = LearnerSession(CFG, state_path=str(p))
    assert not s.resume()
    assert 'is a folder' in s.problems[0] and 'left it as it is' in s.problems[0]
    r = s.react('hit')
    with pytest.raises(StateSaveError, match='is a folder') as e:
        s.feedback(r == 'evade')
    assert isinstance(e.value, OSError)   # the node's on_light catches OSError
    assert s.learner.updates == 1 and s.last_feedback == (r == 'evade'), 'the update is kept in memory'
    assert sorted(os.listdir(p)) == ['keep.txt'] and (p / 'keep.txt').read_text() == 'mine'
    assert sorted(os.listdir(tmp_path)) == ['state.json'], 'nothing moved, no temporary file left'


def test_save_failure_is_a_clear_error_and_keeps_the_state_in_memory(tmp_path):
    blocker = tmp_path / 'not_a_folder'
    blocker.write_text('a file where the state folder should be')
    p = str(blocker / 'state.json')   # unwritable whoever runs the test (root ignores chmod)
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume()
    s.react('hit')
    with pytest.raises(StateSaveError) as e:
        s.feedback(True)
    assert p in str(e.value) and 'in memory' in str(e.value)
    values, _, updates = s.table()
    assert updates == 1 and np.abs(values).sum() > 0
    s.react('hug')
    with pytest.raises(StateSaveError):
        s.feedback(False)
    assert s.table()[2] == 2, 'later updates are kept too'


def test_save_that_fails_after_the_temporary_file_leaves_nothing_behind(tmp_path, monkeypatch):
    p = str(tmp_path / 'state.json')
    save_state(p, {'a': 1})

    def fail(*_):
        raise OSError(28, 'No space left on device')
    monkeypatch.setattr(os, 'replace', fail)
    with pytest.raises(StateSaveError, match='No space left'):
        StateStore(p).save({'a': 2})
    monkeypatch.undo()
    assert sorted(os.listdir(tmp_path)) == ['state.json'] and load_state(p) == {'a': 1}


# -- 3. deeply nested matrix and sequence files --------------------------------------------------------------
def _tool_env():
    return dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, 'src'), os.path.join(ROOT, '.pydeps'),
                                                        os.environ.get('PYTHONPATH', '')]))


def _toy_dataset(folder, n=4):
    datasets.write_dataset(str(folder), [f'm{i}.yaml' for i in range(n)], [f'g{i % 2}' for i in range(n)],
                           [np.eye(4) * (i + 1) for i in range(n)])


NESTED = {'flow_100k': '%YAML:1.0\n---\nmat: ' + '[' * 100_000 + '\n',
          'maps_50k': '%YAML:1.0\n---\nmat: ' + '{a: ' * 50_000 + '1' + '}' * 50_000 + '\n',
          'dashes_50k': '%YAML:1.0\n---\nmat:\n  ' + '- ' * 50_000 + '1\n',
          'quoted_closers': '%YAML:1.0\n---\nmat: ' + '[ "]", ' * 30_000 + '\n'}


@pytest.mark.parametrize('kind', sorted(NESTED))
def test_deeply_nested_matrix_file_is_a_clear_error_not_a_crash(tmp_path, kind):
    # In a child process: before the fix this segfaulted (OpenCV's recursive parser), which would end pytest too.
    _toy_dataset(tmp_path)
    (tmp_path / 'm1.yaml').write_text(NESTED[kind])
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'check_dataset'), str(tmp_path)],
                       capture_output=True, text=True, env=_tool_env(), timeout=120)
    assert p.returncode == 1, p.stderr[-2000:]
    assert str(tmp_path / 'm1.yaml') in p.stderr and 'nested more than' in p.stderr


def test_deeply_nested_sequence_file_is_a_clear_error_not_a_crash(tmp_path):
    seq = tmp_path / 'sequences'
    seq.mkdir()
    (seq / 's.yaml').write_text('%YAML:1.0\n---\nformat: gesture_learning/sequence\nmat: ' + '[' * 100_000 + '\n')
    code = ('import sys\nfrom gesture_learning import baselines, datasets\ntry:\n    baselines.read_sequence(sys.argv[1])'
            '\nexcept datasets.DatasetError as e:\n    print(e)\n    sys.exit(3)\n')
    p = subprocess.run([sys.executable, '-c', code, str(seq / 's.yaml')], capture_output=True, text=True,
                       env=_tool_env(), timeout=120)
    assert p.returncode == 3, p.stderr[-2000:]
    assert str(seq / 's.yaml') in p.stdout and 'nested more than' in p.stdout


def test_shallow_files_still_load(tmp_path):
    _toy_dataset(tmp_path)
    assert len(datasets.read_dataset(str(tmp_path)).files) == 4
    legacy = '%YAML:1.0\nmat: !!opencv-matrix\n   data: [ 1., 2., -3.,\n      4. ]\n   rows: 2\n   cols: 2\n   dt: d\n'
    (tmp_path / 'legacy.yaml').write_text(legacy)
    assert datasets.read_matrix(str(tmp_path / 'legacy.yaml')).tolist() == [[1, 2], [-3, 4]]


@pytest.mark.parametrize('rows', ['.nan', '.inf', '2.5', '-1'])
def test_matrix_with_non_integer_rows_is_a_dataset_error(tmp_path, rows):
    p = tmp_path / 'm.yaml'
    p.write_text(f'%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: {rows}\n   cols: 1\n   dt: d\n   data: [ 1. ]\n')
    with pytest.raises(datasets.DatasetError, match="m.yaml: 'mat' has rows="):
        datasets.read_matrix(str(p))


# -- 4. labels.csv that is not UTF-8 --------------------------------------------------------------------------
def test_labels_csv_not_utf8_names_the_file_and_line_everywhere(tmp_path):
    _toy_dataset(tmp_path)
    csv_path = tmp_path / 'labels.csv'
    csv_path.write_bytes(csv_path.read_bytes().replace(b'g1', b'g\xe91'))   # latin-1 e-acute, line 3
    with pytest.raises(datasets.DatasetError, match=r'labels.csv: line 3: not UTF-8'):
        datasets.read_dataset(str(tmp_path))
    env = _tool_env()
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'check_dataset'), str(tmp_path)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 1 and f'{csv_path}: line 3: not UTF-8' in p.stderr and 'Traceback' not in p.stderr
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evaluate_dataset'), '--data', str(tmp_path),
                        '--protocol', 'kfold:2', '--seeds', '1', '--json', str(tmp_path / 'o.json'), '--quiet',
                        '--set', 'pose_summary.time_bins=0'], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 1 and f'{csv_path}: line 3: not UTF-8' in p.stderr, p.stderr[-2000:]


def test_labels_csv_with_an_oversized_field_is_a_dataset_error(tmp_path):
    _toy_dataset(tmp_path)
    with open(tmp_path / 'labels.csv', 'a') as f:
        f.write('x.yaml,"' + 'a' * 200_000 + '"\n')
    with pytest.raises(datasets.DatasetError, match=r'labels.csv: line \d+: not valid CSV'):
        datasets.read_dataset(str(tmp_path))


# -- 5. evolution settings: ranges, types, --json -------------------------------------------------------------
from gesture_learning.evolution import bank as bank_mod   # noqa: E402


@pytest.mark.parametrize('override,field', [  # the review's three, then more of the same kind
    ('substrate.size=2000', 'substrate.size'), ('pose_summary.time_bins=100000', 'pose_summary.time_bins'),
    ('substrate.weight_threshold=abc', 'substrate.weight_threshold'),
    ('classifier.hidden_layers=[100000]', 'classifier.hidden_layers'), ('bank.detectors=true', 'bank.detectors'),
    ('classifier.alpha=.nan', 'classifier.alpha')])
def test_review_overrides_are_refused_naming_the_key(override, field):
    with pytest.raises(bank_mod.SettingsError, match=rf'^--set: (field \')?{field}'):
        bank_mod.load_settings(None, bank_mod.parse_overrides([override]))


@pytest.mark.parametrize('section,key', [(n[0], n[1]) for n in bank_mod.NUMBERS])
def test_every_numeric_setting_refuses_text_and_out_of_range(section, key):
    for bad in ('abc', '[1, 2]', '1e400', '-1e300', '1e300'):
        with pytest.raises(bank_mod.SettingsError, match=rf"--set: field '{section}.{key}'"):
            bank_mod.load_settings(None, bank_mod.parse_overrides([f'{section}.{key}={bad}']))


def test_numeric_settings_keep_their_meaning():
    s = bank_mod.load_settings(None, bank_mod.parse_overrides(['classifier.epsilon=1e-6', 'bank.detectors=3.0',
                                                               'substrate.size=1024']))
    assert s['classifier']['epsilon'] == 1e-6 and s['bank']['detectors'] == 3 and type(s['bank']['detectors']) is int
    assert s['substrate']['size'] == 1024   # the C++ detector reader's upper bound (model.cpp)


def test_bad_setting_in_a_file_names_the_file(tmp_path):
    cfg = tmp_path / 'evolution.yaml'
    ini = os.path.join(ROOT, 'config', 'cppn_neat.ini')
    cfg.write_text(f'neat_config: {ini}\nsubstrate:\n  size: 2000\n')
    with pytest.raises(bank_mod.SettingsError, match=rf"^{cfg}: field 'substrate.size' must be in \[2, 1024\]"):
        bank_mod.load_settings(str(cfg))
    cfg.write_bytes(b'substrate: {size: \xe9}\n')
    with pytest.raises(bank_mod.SettingsError, match=rf'^{cfg}: not UTF-8'):
        bank_mod.load_settings(str(cfg))
    cfg.write_text('- a list\n')
    with pytest.raises(bank_mod.SettingsError, match=rf'^{cfg}: the file must be a mapping'):
        bank_mod.load_settings(str(cfg))


@pytest.mark.parametrize('item', ['=3', 'bank..detectors=3', 'bank.detectors=[1'])
def test_malformed_set_is_a_settings_error(item):
    with pytest.raises(bank_mod.SettingsError, match="--set '"):
        bank_mod.parse_overrides([item])


@pytest.mark.parametrize('tool', ['evaluate_dataset', 'evolve_detectors'])
def test_tools_exit_non_zero_with_the_key_named(tmp_path, tool):
    _toy_dataset(tmp_path / 'd')
    out = ['--json', str(tmp_path / 'o.json'), '--protocol', 'kfold:2'] if tool == 'evaluate_dataset' else \
        ['--out', str(tmp_path / 'out')]
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', tool), '--data', str(tmp_path / 'd'), '--quiet',
                        '--set', 'substrate.weight_threshold=abc'] + out, capture_output=True, text=True,
                       env=_tool_env(), timeout=300)
    assert p.returncode == 1 and "field 'substrate.weight_threshold' must be a number" in p.stderr, p.stderr[-2000:]
    assert 'Traceback' not in p.stderr


def test_json_in_a_missing_folder_is_refused_and_nothing_created(tmp_path):
    _toy_dataset(tmp_path / 'd')
    target = tmp_path / 'missing' / 'deeper' / 'x.json'
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evaluate_dataset'), '--data', str(tmp_path / 'd'),
                        '--protocol', 'kfold:2', '--json', str(target), '--quiet'], capture_output=True, text=True,
                       env=_tool_env(), timeout=300)
    assert p.returncode != 0 and f'{tmp_path / "missing" / "deeper"} does not exist' in p.stderr, p.stderr[-2000:]
    assert not (tmp_path / 'missing').exists()


# -- 6. learner node settings -----------------------------------------------------------------------------------
from gesture_learning.learning.session import ConfigError, load_config, validate_config   # noqa: E402


@pytest.mark.parametrize('node,field', [({'feedback_timeout': 'abc'}, 'node.feedback_timeout'),
                                        ({'table_origin': [0.0, 1.0]}, 'node.table_origin'),
                                        ({'table_origin': [0.0, 'x', 1.0]}, 'node.table_origin'),
                                        ({'light_position': 3}, 'node.light_position'),
                                        ({'feedback_timeout': 0}, 'node.feedback_timeout'),
                                        ({'min_light_confidence': float('nan')}, 'node.min_light_confidence'),
                                        ({'perturb': 'false'}, 'node.perturb'),
                                        ({'gesture_topic': 3}, 'node.gesture_topic'),
                                        ([1, 2], 'node')])
def test_bad_node_settings_are_named(node, field):
    with pytest.raises(ConfigError, match=rf"^params: field '{field}'"):
        validate_config(dict(CFG, node=node), 'params')


def test_shipped_node_settings_are_read_as_before():
    opt = load_config(os.path.join(ROOT, 'config', 'learning.yaml'))['node']
    assert opt['feedback_timeout'] == 20.0 and opt['table_origin'] == [0.0, -1.5, 1.5] and opt['perturb'] is True
    assert validate_config(CFG, 'x')['node']['light_position'] == [1.0, 0.0, 0.75]   # defaults without a node section


@pytest.mark.parametrize('seed', ['abc', 1.5, True, -1])
def test_bad_learner_seed_is_a_config_error(seed):   # experiment.launch passes seed:=... as learner/seed
    with pytest.raises(ConfigError, match='learner.seed'):
        LearnerSession(dict(CFG, learner={'kind': 'bayes', 'seed': seed}), 'params')


def test_bad_persistence_section_is_a_config_error():
    with pytest.raises(ConfigError, match='persistence'):
        LearnerSession(dict(CFG, persistence=[1]), 'params')


# -- 7. evolution workers die with their parent -----------------------------------------------------------------
def _alive(pid):
    """Running (not gone, not a zombie waiting to be reaped)."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            return f.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def test_kill_9_of_the_parent_ends_its_workers(tmp_path):
    import select
    import signal
    import time
    parent = subprocess.Popen([sys.executable, os.path.join(HERE, 'parallel_parent.py')], stdout=subprocess.PIPE,
                              env=_tool_env())
    workers = []
    try:
        deadline = time.monotonic() + 120   # two spawned interpreters importing numpy, on a loaded machine
        # Raw reads of the pipe: select() sees the file descriptor, and a buffered readline() could take both
        # workers' lines at once and leave the second in Python's buffer, where select() never sees it.
        pending = b''
        while len(workers) < 2 and time.monotonic() < deadline:
            if select.select([parent.stdout], [], [], 1.0)[0]:
                chunk = os.read(parent.stdout.fileno(), 4096)
                if not chunk:
                    break   # the parent closed its output (it died)
                pending += chunk
                *lines, pending = pending.split(b'\n')
                workers += [int(line.split()[1]) for line in lines if line.startswith(b'worker ')]
        assert len(workers) == 2, 'the workers did not start'
        assert all(_alive(w) for w in workers)
        parent.send_signal(signal.SIGKILL)
        parent.wait(30)
        deadline = time.monotonic() + 10
        while any(_alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(w) for w in workers), f'workers {workers} outlived their killed parent'
    finally:
        if parent.poll() is None:
            parent.kill()
        for w in workers:   # only the pids this test started
            if _alive(w):
                os.kill(w, signal.SIGKILL)


# -- 8. classifier models whose numbers overflow --------------------------------------------------------------
import yaml   # noqa: E402

from gesture_learning import classifier   # noqa: E402

SHIPPED_CLASSIFIER = os.path.join(ROOT, 'models', 'two', 'classifier.yaml')


def _model_file(tmp_path, edit):
    with open(SHIPPED_CLASSIFIER) as f:
        doc = yaml.safe_load(f)
    edit(doc)
    path = tmp_path / 'classifier.yaml'
    path.write_text(yaml.safe_dump(doc))
    return str(path), doc


def test_output_scale_1e308_gives_an_error_not_nan_probabilities(tmp_path):
    def edit(doc):
        for pair in doc['output_scale']:
            pair[0] = 1e308
    path, doc = _model_file(tmp_path, edit)
    model = classifier.read(path)   # finite numbers: the file itself is well-formed
    F = np.random.default_rng(0).normal(size=(5, doc['inputs'])) * 3
    with pytest.raises(classifier.ModelError, match=r'^' + path + r': the scaled outputs of input row \d+ are not '
                                                                  r'finite'):
        classifier.predict_proba(model, F, source=path)


@pytest.mark.parametrize('edit,field', [
    (lambda d: d['output_scale'][0].__setitem__(0, float('inf')), r'output_scale\[0\]\[0\]'),
    (lambda d: d['input_scale'][1].__setitem__(1, float('nan')), r'input_scale\[1\]\[1\]'),
    (lambda d: d['layers'][0]['weights'][0].__setitem__(0, 'x'), r'layers\[0\].weights\[0\]\[0\]'),
    (lambda d: d['layers'][0].__setitem__('bias', [0.0]), r'layers\[0\].bias'),
    (lambda d: d['probabilities'].__setitem__('temperature', float('inf')), 'probabilities.temperature'),
    (lambda d: d['probabilities'].__setitem__('temperature', 0), 'probabilities.temperature'),
    (lambda d: d.__setitem__('layers', [7]), r'layers\[0\]'),
    (lambda d: d.__setitem__('class_names', ['a', 'a']), 'class_names')])
def test_non_finite_or_malformed_model_values_are_refused_by_name(tmp_path, edit, field):
    path, _ = _model_file(tmp_path, edit)
    with pytest.raises(classifier.ModelError, match=rf"^{path}: (field '{field}|the last layer)"):
        classifier.read(path)


def test_non_finite_inputs_are_refused():
    model = classifier.read(SHIPPED_CLASSIFIER)
    F = np.zeros((2, model['inputs']))
    F[1, 0] = np.nan
    with pytest.raises(classifier.ModelError, match='input row 1'):
        classifier.predict_proba(model, F)
    assert np.allclose(classifier.predict_proba(model, F[:1]).sum(), 1.0)
