"""Property-based tests of the Python readers (issue #20): any input either loads to a valid object or raises the
reader's own documented error type (never another exception, never a hang), and what a writer wrote reads back.

Inputs are drawn by hypothesis from grammars of each format (tokens of OpenCV YAML, CSV cells, YAML documents,
JSON values) and from raw bytes. Deterministic (derandomize=True: the same examples on every run) and bounded:
max_examples per test keeps the whole file well under 30 s on the shared 2-core machine; a per-example alarm
turns a hang into a failure."""
import functools
import json
import math
import os
import signal
import tempfile

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_learning import yaml_text
from gesture_learning import baselines, classifier, datasets
from gesture_learning.evolution import bank
from gesture_learning.learning.settings import LEARNING
from gesture_learning.learning.persistence import CorruptStateError, load_state, save_state
from gesture_learning.learning.session import ConfigError, LearnerSession, load_config

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
FUZZ = settings(max_examples=100, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
HANG_S = 10   # one example taking longer than this is a hang


def no_hang(fn):
    """Fails an example that runs longer than HANG_S (SIGALRM), instead of letting the suite hang."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        def alarm(*_):
            raise TimeoutError(f'{fn.__name__}: one example ran longer than {HANG_S} s')
        old = signal.signal(signal.SIGALRM, alarm)
        signal.alarm(HANG_S)
        try:
            return fn(*args, **kwargs)
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)
    return wrapper


_TMP = tempfile.TemporaryDirectory(prefix='fuzz_readers_')   # every example's files, removed after the module


@pytest.fixture(autouse=True, scope='module')
def _remove_files():
    yield
    _TMP.cleanup()


def _file(data, name='f.yaml'):
    folder = tempfile.mkdtemp(dir=_TMP.name)
    path = os.path.join(folder, name)
    with open(path, 'wb' if isinstance(data, bytes) else 'w') as f:
        f.write(data)
    return path


# -- OpenCV FileStorage YAML: matrix files, sequence files, the legacy (OpenCV 2/3) normaliser ----------------
CV_TOKENS = ['mat', ': ', ':', '!!opencv-matrix', '\n', '   ', ' ', 'rows', 'cols', 'dt', 'data', 'd', 'f', 'u',
             'i', '[', ']', '{', '}', ',', '- ', '1', '2', '-3.5', '0', '.nan', '.inf', '1e308', '"', "'", '#',
             '---', '%YAML:1.0', 'format', 'gesture_learning/sequence', 'version', 'label', 'x']
cv_text = st.lists(st.sampled_from(CV_TOKENS), max_size=60).map(''.join)
cv_document = st.one_of(cv_text.map(lambda t: '%YAML:1.0\n' + t),
                        cv_text.map(lambda t: '%YAML:1.0\n---\nmat: !!opencv-matrix\n' + t), cv_text)
finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, width=64)


matrices = st.tuples(st.integers(1, 6), st.integers(1, 6)).flatmap(
    lambda rc: st.lists(finite, min_size=rc[0] * rc[1], max_size=rc[0] * rc[1]).map(
        lambda v: np.array(v, dtype=np.float64).reshape(rc)))


@FUZZ
@given(st.one_of(cv_document, st.binary(max_size=200)))
@no_hang
def test_read_matrix_loads_a_finite_matrix_or_raises_dataset_error(doc):
    path = _file(doc)
    try:
        m = datasets.read_matrix(path)
    except datasets.DatasetError as e:
        assert path in str(e)
        return
    assert m.ndim == 2 and m.size >= 1 and np.all(np.isfinite(m))


@FUZZ
@given(cv_document)
@no_hang
def test_legacy_normaliser_returns_text_or_raises_dataset_error(doc):
    try:
        out = datasets.normalise_legacy_yaml(doc, 'src.yaml')
    except datasets.DatasetError as e:
        assert str(e).startswith('src.yaml: ')
        return
    assert isinstance(out, str)


@FUZZ
@given(matrices)
@no_hang
def test_matrix_round_trip(m):
    path = _file(b'')
    datasets.write_matrix(path, m)
    np.testing.assert_array_equal(datasets.read_matrix(path), m)


@FUZZ
@given(matrices, st.permutations(['rows', 'cols', 'dt', 'data']), st.integers(1, 4))
@no_hang
def test_legacy_matrix_round_trip(m, order, per_line):
    """An OpenCV 2/3 file (no '---', keys in any order, data wrapped over lines) reads as the matrix it holds."""
    values = [repr(float(v)) for v in m.ravel()]
    lines = [', '.join(values[i:i + per_line]) for i in range(0, len(values), per_line)]
    fields = {'rows': f'   rows: {m.shape[0]}', 'cols': f'   cols: {m.shape[1]}', 'dt': '   dt: d',
              'data': '   data: [ ' + ',\n       '.join(lines) + ' ]'}
    text = '%YAML:1.0\nmat: !!opencv-matrix\n' + '\n'.join(fields[k] for k in order) + '\n'
    np.testing.assert_array_equal(datasets.read_matrix(_file(text)), m)


@FUZZ
@given(st.one_of(cv_document, st.binary(max_size=200)))
@no_hang
def test_read_sequence_loads_or_raises_dataset_error(doc):
    path = _file(doc)
    try:
        mat, label = baselines.read_sequence(path)
    except datasets.DatasetError as e:
        assert path in str(e)
        return
    assert mat.shape[1] == baselines.SEQUENCE_COLUMNS and np.all(np.isfinite(mat)) and isinstance(label, str)


# -- labels.csv ---------------------------------------------------------------------------------------------
CSV_CELLS = ['file', 'label', 'split', 'm0.yaml', 'm1.yaml', 'missing.yaml', 'train', 'test', 'g0', 'g1', '',
             ' ', '"', 'a,b', '\xe9']
csv_text = st.lists(st.lists(st.sampled_from(CSV_CELLS), max_size=4).map(','.join), max_size=6).map('\n'.join)


def _two_matrix_folder():
    folder = tempfile.mkdtemp(dir=_TMP.name)
    for i in range(2):
        datasets.write_matrix(os.path.join(folder, f'm{i}.yaml'), np.eye(3) * (i + 1))
    return folder


@FUZZ
@given(st.one_of(csv_text.map(lambda t: t.encode('utf-8')), csv_text.map(lambda t: t.encode('latin-1')),
                 st.binary(max_size=120)))
@no_hang
def test_labels_csv_loads_or_raises_dataset_error(raw):
    folder = _two_matrix_folder()
    with open(os.path.join(folder, 'labels.csv'), 'wb') as f:
        f.write(raw)
    try:
        ds = datasets.read_dataset(folder)
    except datasets.DatasetError as e:
        assert folder in str(e)
        return
    assert len(ds.files) == len(ds.labels) == len(ds.matrices) == len(ds.splits) >= 1
    assert all(s in ('', 'train', 'test') for s in ds.splits)


label_names = st.text(st.characters(whitelist_categories=('L', 'N'), whitelist_characters='_-'), min_size=1,
                      max_size=8)


@FUZZ
@given(st.lists(st.tuples(label_names, matrices, st.sampled_from(['train', 'test'])), min_size=1, max_size=4),
       st.booleans())
@no_hang
def test_dataset_round_trip(entries, with_splits):
    folder = tempfile.mkdtemp(dir=_TMP.name)
    files = [f'e{i}.yaml' for i in range(len(entries))]
    labels, mats, splits = [e[0] for e in entries], [e[1] for e in entries], [e[2] for e in entries]
    datasets.write_dataset(folder, files, labels, mats, splits if with_splits else None)
    ds = datasets.read_dataset(folder)
    assert ds.files == files and ds.labels == labels and ds.splits == (splits if with_splits else [''] * len(files))
    for a, b in zip(ds.matrices, mats):
        np.testing.assert_array_equal(a, b)


# -- model files: classifier.yaml, detectors.yaml -------------------------------------------------------------
yaml_scalars = st.one_of(st.none(), st.booleans(), st.integers(-3, 40), st.floats(allow_nan=True),
                         st.sampled_from(['softmax', 'identity', 'sigmoid_sym', 'tanh', 'inter_area', 'minmax', 'x',
                                          'gesture_learning/classifier', 'gesture_learning/detectors']))
yaml_values = st.recursive(yaml_scalars, lambda c: st.one_of(st.lists(c, max_size=4),
                                                             st.dictionaries(st.sampled_from(
                                                                 ['format', 'version', 'weights', 'bias', 'layers',
                                                                  'activation', 'alpha', 'beta', 'inputs', 'x']),
                                                                 c, max_size=4)), max_leaves=12)
# Small valid models (the shipped ones hold thousands of numbers, slow for PyYAML's pure-Python dump and load)
SHIPPED_CLASSIFIER = {
    'format': 'gesture_learning/classifier', 'version': 1, 'class_names': ['hit', 'hug'], 'inputs': 3,
    'input_scale': [[1.0, 0.0]] * 3,
    'layers': [{'activation': 'sigmoid_sym', 'alpha': 1.0, 'beta': 1.0, 'weights': [[0.1, 0.2, 0.3]] * 2,
                'bias': [0.0, 0.1]},
               {'activation': 'identity', 'weights': [[1.0, -1.0], [-1.0, 1.0]], 'bias': [0.0, 0.0]}],
    'output_scale': [[1.0, 0.0]] * 2, 'probabilities': {'method': 'softmax', 'temperature': 1.0},
    'pose_summary': {'time_bins': 0, 'vertices': [], 'spread': False}}
SHIPPED_BANK = {
    'format': 'gesture_learning/detectors', 'version': 1, 'substrate_size': 3,
    'preprocessing': {'resize': 'inter_area', 'normalisation': 'minmax'}, 'activation': 'tanh', 'seed': 1,
    'detectors': [{'id': i, 'bias': 0.1 * i, 'weights': [0.01 * j for j in range(9)]} for i in range(2)]}
SHIPPED_LDA = {
    'format': 'gesture_learning/classifier', 'version': 1, 'kind': 'lda', 'class_names': ['hit', 'hug', 'wave'],
    'inputs_from': 'detectors_and_pose_summary', 'inputs': 3, 'input_scale': [[1.0, 0.0]] * 3,
    'coef': [[0.1, 0.2, 0.3], [-0.3, 0.0, 0.5], [0.0, 1.0, -1.0]], 'intercept': [0.0, 0.1, -0.1],
    'pose_summary': {'time_bins': 1, 'vertices': ['left_hand'], 'spread': False}}
LDA_FIELDS = ['kind', 'inputs_from', 'class_names', 'inputs', 'input_scale', 'coef', 'intercept', 'pose_summary',
              'format', 'version']
CLASSIFIER_FIELDS = ['class_names', 'inputs', 'input_scale', 'layers', 'output_scale', 'probabilities',
                     'pose_summary', 'format', 'version']
BANK_FIELDS = ['substrate_size', 'preprocessing', 'activation', 'detectors', 'format', 'version']


def _mutated(doc, fields):
    """A valid model with one field replaced by a drawn value (so the reader gets past the header)."""
    return st.tuples(st.sampled_from(fields), yaml_values).map(lambda kv: {**doc, kv[0]: kv[1]})


def _dump(doc):
    return yaml_text.dump(doc, default_flow_style=None)


@FUZZ
@given(st.one_of(_mutated(SHIPPED_CLASSIFIER, CLASSIFIER_FIELDS), yaml_values.map(
    lambda v: {'format': 'gesture_learning/classifier', 'version': 1, 'layers': v})))
@no_hang
def test_classifier_reader_loads_or_raises_model_error(doc):
    _read_and_classify(doc)


def _read_and_classify(doc):
    """A classifier file of any kind is refused with a ModelError naming it, or gives finite probabilities."""
    path = _file(_dump(doc))
    try:
        m = classifier.read(path)
    except classifier.ModelError as e:
        assert path in str(e)
        return
    F = np.zeros((1, m['inputs']))
    try:
        p = classifier.predict_proba(m, F, path)
    except classifier.ModelError:
        return
    assert p.shape == (1, len(m['class_names'])) and np.all(np.isfinite(p))


@FUZZ
@given(st.one_of(_mutated(SHIPPED_LDA, LDA_FIELDS), _mutated(dict(SHIPPED_LDA, inputs_from='pose_summary', inputs=2,
                                                                  input_scale=[[1.0, 0.0]] * 2,
                                                                  coef=[[0.1, 0.2]] * 3), LDA_FIELDS)))
@no_hang
def test_lda_classifier_reader_loads_or_raises_model_error(doc):
    _read_and_classify(doc)


@FUZZ
@given(st.one_of(st.binary(max_size=200), cv_text))
@no_hang
def test_model_readers_refuse_non_model_bytes_by_their_error(raw):
    for reader, error in ((classifier.read, classifier.ModelError), (bank.read_bank, bank.BankError)):
        path = _file(raw)
        with pytest.raises(error, match='^' + path):
            reader(path)


@FUZZ
@given(_mutated(SHIPPED_BANK, BANK_FIELDS))
@no_hang
def test_bank_reader_loads_or_raises_bank_error(doc):
    path = _file(_dump(doc))
    try:
        b = bank.read_bank(path)
    except bank.BankError as e:
        assert path in str(e)
        return
    assert b['W'].shape == (len(b['b']), b['size'] ** 2) and np.all(np.isfinite(b['W']))


@FUZZ
@given(st.lists(st.lists(finite, min_size=3, max_size=3), min_size=1, max_size=3), st.floats(0.1, 5.0))
@no_hang
def test_classifier_round_trip(rows, temperature):
    model = dict(SHIPPED_CLASSIFIER, layers=[{'activation': 'identity', 'weights': [rows[0], rows[-1]],
                                              'bias': [0.5, -0.5]}],
                 probabilities={'method': 'softmax', 'temperature': temperature})
    path = _file(b'')
    classifier.write(path, model)
    back = classifier.read(path)
    assert back['layers'] == model['layers'] and back['probabilities'] == model['probabilities']
    assert classifier.read(_file(_dump(SHIPPED_CLASSIFIER)))['inputs'] == 3   # the fuzzed models start valid
    assert classifier.read(_file(_dump(SHIPPED_LDA)))['kind'] == 'lda'
    assert bank.read_bank(_file(_dump(SHIPPED_BANK)))['W'].shape == (2, 9)


# -- learner state ------------------------------------------------------------------------------------------
json_values = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(-2 ** 70, 2 ** 70),
                                     st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=5)),
                           lambda c: st.one_of(st.lists(c, max_size=4), st.dictionaries(st.text(max_size=4), c,
                                                                                        max_size=4)),
                           max_leaves=15)
CFG = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back'], 'learner': {'kind': 'thompson'}}


@FUZZ
@given(st.one_of(st.binary(max_size=200), json_values.map(lambda v: json.dumps(v).encode())))
@no_hang
def test_load_state_returns_a_payload_or_raises_corrupt_state_error(raw):
    path = _file(raw, 'state.json')
    try:
        payload = load_state(path)
    except CorruptStateError as e:
        assert path in str(e)
        return
    assert isinstance(payload, dict)


@FUZZ
@given(st.dictionaries(st.text(max_size=6), json_values, max_size=5))
@no_hang
def test_state_round_trip(payload):
    path = _file(b'', 'state.json')
    save_state(path, payload)
    assert load_state(path) == json.loads(json.dumps(payload))


def _learner_state():
    s = LearnerSession(CFG, state_path=_file(b'', 'unused.json'))
    return s._payload()


LEARNER_STATE = _learner_state()


@FUZZ
@given(st.sampled_from(['learner', 'kind', 'n_gestures', 'batch', 'params', 'updates', 'rng', 'successes',
                        'failures', 'last_feedback']), json_values)
@no_hang
def test_resume_with_any_checksummed_state_resumes_or_sets_it_aside(field, value):
    """A file with a valid checksum (so every check after it is exercised) never kills the session."""
    payload = json.loads(json.dumps(LEARNER_STATE))
    if field in ('learner', 'last_feedback'):
        payload[field] = value
    else:
        payload['learner'][field] = value
    path = _file(b'', 'state.json')
    save_state(path, payload)
    s = LearnerSession(CFG, state_path=path)
    if s.resume():
        assert s.learner.updates >= 0
        s.react('hit')
        s.feedback(True)   # the resumed learner works
    else:
        assert s.problems and 'moved it to' in s.problems[0]


# -- configuration files ------------------------------------------------------------------------------------
SETTINGS_KEYS = [(n[0], n[1]) for n in bank.NUMBERS] + [('pose_summary', 'time_bins'), ('classifier', 'loss'),
                                                        ('classifier', 'hidden_layers'), ('objective', 'targets')]


@FUZZ
@given(st.lists(st.tuples(st.sampled_from(SETTINGS_KEYS), yaml_values), max_size=3))
@no_hang
def test_evolution_settings_load_or_raise_settings_error(items):
    doc = {'neat_config': os.path.join(ROOT, 'config', 'cppn_neat.ini')}
    for (section, key), value in items:
        doc.setdefault(section, {})[key] = value
    path = _file(_dump(doc))
    try:
        s = bank.load_settings(path)
    except bank.SettingsError as e:
        assert str(e).startswith(path)
        return
    assert 2 <= s['substrate']['size'] <= 1024 and 0 <= s['pose_summary']['time_bins'] <= 100
    for section, key, typ, *_ in bank.NUMBERS:
        assert type(s[section][key]) is typ and math.isfinite(s[section][key])


@FUZZ
@given(st.one_of(st.binary(max_size=120), yaml_values.map(_dump)))
@no_hang
def test_learning_config_loads_or_raises_config_error(raw):
    path = _file(raw)
    try:
        load_config(path)
    except ConfigError as e:
        assert str(e).startswith(path)


NODE_SETTINGS = [st_.key.split('.', 1)[1] for st_ in LEARNING.settings if st_.key.startswith('node.')]


@FUZZ
@given(st.dictionaries(st.sampled_from(NODE_SETTINGS), yaml_values, max_size=4))
@no_hang
def test_node_settings_read_or_raise_config_error(node):
    try:
        opt = LearnerSession({'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back'],
                              'learner': {'kind': 'confidence_table'}, 'node': node}, 'params',
                             state_path=os.path.join(tempfile.gettempdir(), 'fuzz_unused_state.json')).settings['node']
    except ConfigError as e:
        assert str(e).startswith("params: field 'node")
        return
    types = {st_.key.split('.', 1)[1]: st_.type for st_ in LEARNING.settings if st_.key.startswith('node.')}
    assert all(math.isfinite(v) for k, v in opt.items() if types[k] == 'float')
    assert all(len(opt[k]) == 3 for k in opt if types[k] == 'point')
