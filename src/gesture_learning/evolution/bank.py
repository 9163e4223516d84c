"""The detector bank: settings, one evolution task per detector (local processes or Dask), detectors.yaml.

Settings come from config/evolution.yaml (every tunable with unit and default there); `load_settings` fills in
defaults and refuses unknown or bad fields with a message naming the field.
"""
import copy
import math
import os
from typing import Dict, List, Optional, Sequence

import numpy as np
import yaml

from .. import model_files, pose_summary, preprocessing
from . import cppn
from .evolve import detector_seed, evolve_detector, make_neat_config
from gesture_learning import yaml_text

DETECTORS_FORMAT = 'gesture_learning/detectors'
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CONFIG = os.path.normpath(os.path.join(HERE, '..', '..', '..', 'config', 'evolution.yaml'))

DEFAULTS = {
    'substrate': {'size': 10, 'weight_threshold': 0.2, 'max_weight': 1.0},
    'preprocessing': {'resize': 'inter_area', 'normalisation': 'minmax'},
    'neat_config': 'cppn_neat.ini',
    'bank': {'detectors': 50, 'generations': 60, 'checkpoint_every': 10, 'distinct_correlation': 0.98,
             'descriptor_examples': 120},
    'novelty': {'k': 15, 'archive_threshold': 0.05, 'lower_after': 5, 'lower_factor': 0.95, 'raise_above': 4,
                'raise_factor': 1.2, 'archive_max_size': 300, 'objective_mix': 0.8},
    'objective': {'targets': 'mixed', 'sample_fraction': 1.0},
    'classifier': {'hidden_layers': [32], 'max_iterations': 300, 'epsilon': 1e-6, 'rprop_dw0': 0.1,
                   'curve_every': 10, 'alpha': 1.0, 'beta': 1.0, 'validation_folds': 3, 'noise_copies': 0,
                   'noise_std': 0.3, 'loss': 'cross_entropy', 'l2_penalty': 1.0},
    'pose_summary': {'time_bins': 3, 'vertices': ['left_elbow', 'right_elbow', 'left_hand', 'right_hand'],
                     'spread': True},
}
TARGETS = ('mixed', 'one_vs_rest', 'random_halves')


class SettingsError(ValueError):
    """A bad field in the evolution settings; the message names the file and the field."""


def _merge(defaults: Dict, given: Dict, source: str, where: str = '') -> Dict:
    out = copy.deepcopy(defaults)
    if given is None:
        return out
    if not isinstance(given, dict):
        raise SettingsError(f"{source}: {'field ' + repr(where[:-1]) if where else 'the file'} must be a mapping, "
                            f"got {type(given).__name__}")
    for k, v in given.items():
        if k not in defaults:
            raise SettingsError(f"{source}: unknown field '{where}{k}' (known: {sorted(defaults)})")
        if isinstance(defaults[k], dict):
            if not isinstance(v, dict):
                raise SettingsError(f"{source}: field '{where}{k}' must be a mapping")
            out[k] = _merge(defaults[k], v, source, f'{where}{k}.')
        else:
            out[k] = v
    return out


def _fields(tree: Dict, where: str = '') -> set:
    """The dotted field names of a nested mapping ({'bank': {'detectors': 3}} -> {'bank.detectors'})."""
    out = set()
    for k, v in (tree or {}).items():
        out |= _fields(v, f'{where}{k}.') if isinstance(v, dict) else {f'{where}{k}'}
    return out


def load_settings(path: Optional[str] = None, overrides: Optional[Dict] = None) -> Dict:
    """Settings dict with defaults, plus 'neat_ini' (the NEAT config text) resolved relative to the file.
    Errors name the file, or '--set' for a field that an override gave."""
    path = path or DEFAULT_CONFIG
    try:
        with open(path, 'rb') as f:
            given = yaml_text.load(f.read().decode('utf-8'))
    except OSError as e:
        raise SettingsError(f'{path}: cannot open: {e.strerror}') from None
    except UnicodeDecodeError as e:
        raise SettingsError(f'{path}: not UTF-8 text (byte {e.start})') from None
    except yaml.YAMLError as e:
        raise SettingsError(f'{path}: not valid YAML: {e}') from None
    except RecursionError:   # PyYAML composes nested nodes by recursion
        raise SettingsError(f'{path}: nested too deeply to be a settings file') from None
    s = _merge(DEFAULTS, given, path)
    overridden = _fields(overrides)
    if overrides:
        s = _merge(s, overrides, '--set')
    ini = s['neat_config']
    if not isinstance(ini, str) or not ini:
        raise SettingsError(f"{'--set' if 'neat_config' in overridden else path}: field 'neat_config' must be a "
                            f"file name, got {ini!r}")
    ini_path = ini if os.path.isabs(ini) else os.path.join(os.path.dirname(os.path.abspath(path)), ini)
    try:
        with open(ini_path, 'rb') as f:
            s['neat_ini'] = f.read().decode('utf-8')
    except OSError as e:
        raise SettingsError(f"{path}: field 'neat_config': cannot open {ini_path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise SettingsError(f"{path}: field 'neat_config': {ini_path} is not UTF-8 text (byte {e.start})") from None
    validate(s, path, overridden)
    return s


# Every number the settings hold: (section, key, int or float, lowest, highest, highest included). Checked, and
# converted to its type, before anything is sized by them (a substrate of 2000 took all memory, 100 000 time bins
# ran for ever, 'abc' gave a traceback). Upper bounds: substrate.size as the C++ detector reader (model.cpp,
# substrate_size 1..1024; evolution needs >= 2 points per axis); pose_summary.time_bins as
# pose_summary.MAX_TIME_BINS; the other caps are far beyond any useful value and keep a typo from taking the
# machine (memory: detectors x S^2 weights, archive x descriptor, copies x examples; time: generations,
# iterations).
INF = math.inf
NUMBERS = (
    ('substrate', 'size', int, 2, 1024, True),
    ('substrate', 'weight_threshold', float, 0.0, 1.0, False),
    ('substrate', 'max_weight', float, 0.0, 1e6, True),
    ('bank', 'detectors', int, 1, 10_000, True),
    ('bank', 'generations', int, 1, 100_000, True),
    ('bank', 'checkpoint_every', int, 1, 100_000, True),
    ('bank', 'distinct_correlation', float, 0.0, 1.0, True),
    ('bank', 'descriptor_examples', int, 2, 100_000, True),
    ('novelty', 'k', int, 1, 10_000, True),
    ('novelty', 'archive_threshold', float, 0.0, 1e6, True),
    ('novelty', 'lower_after', int, 1, 100_000, True),
    ('novelty', 'lower_factor', float, 0.0, 1.0, False),
    ('novelty', 'raise_above', int, 0, 100_000, True),
    ('novelty', 'raise_factor', float, 1.0, 1e6, True),
    ('novelty', 'archive_max_size', int, 1, 100_000, True),
    ('novelty', 'objective_mix', float, 0.0, 1.0, True),
    ('objective', 'sample_fraction', float, 0.0, 1.0, True),
    ('classifier', 'max_iterations', int, 1, 1_000_000, True),
    ('classifier', 'epsilon', float, 0.0, 1.0, True),
    ('classifier', 'rprop_dw0', float, 0.0, 50.0, True),       # RpropSoftmaxMLP.STEP_MAX
    ('classifier', 'curve_every', int, 1, 1_000_000, True),
    ('classifier', 'alpha', float, 0.0, 1e6, True),
    ('classifier', 'beta', float, 0.0, 1e6, True),
    ('classifier', 'validation_folds', int, 0, 100, True),
    ('classifier', 'noise_copies', int, 0, 1000, True),
    ('classifier', 'noise_std', float, 0.0, 1e6, True),
    ('classifier', 'l2_penalty', float, 0.0, 1e12, True),
)
# lower bounds that are excluded (the others are included)
EXCLUSIVE_LOW = {('substrate', 'max_weight'), ('bank', 'distinct_correlation'), ('novelty', 'archive_threshold'),
                 ('novelty', 'lower_factor'), ('novelty', 'raise_factor'), ('objective', 'sample_fraction'),
                 ('classifier', 'rprop_dw0'), ('classifier', 'alpha'), ('classifier', 'beta')}
MAX_HIDDEN_LAYERS, MAX_LAYER_SIZE = 16, 4096


def number(value, typ, field: str, source: str, low, high, high_included=True, low_included=True):
    """`value` as `typ` (int: an integer, also 3.0; float: a finite number, also a YAML string such as '1e-6',
    which YAML 1.1 does not read as a number), in the range; SettingsError naming the source and field."""
    def fail(what):
        raise SettingsError(f"{source}: field '{field}' {what}, got {value!r}")
    if isinstance(value, bool):
        fail(f'must be a number, not true/false')
    if typ is int:
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if not isinstance(value, int):
            fail('must be an integer')
    else:
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                fail('must be a number')
        if not isinstance(value, (int, float)):
            fail('must be a number')
        value = float(value)
        if not math.isfinite(value):
            fail('must be a finite number')
    low_ok = value >= low if low_included else value > low
    high_ok = value <= high if high_included else value < high
    if not (low_ok and high_ok):
        fail(f"must be in {'[' if low_included else '('}{low:g}, {high:g}{']' if high_included else ')'}")
    return value


def validate(s: Dict, source: str, overridden: Sequence[str] = ()) -> None:
    """Checks (and converts to their types) every field of merged settings; SettingsError names `source`, or
    '--set' for the fields in `overridden`."""
    def origin(field):   # a field, or a section whose fields were checked elsewhere (pose_summary)
        given = any(f == field or f.startswith(field + '.') or field.startswith(f + '.') for f in overridden)
        return '--set' if given else source

    def need(cond, field, what):
        if not cond:
            raise SettingsError(f"{origin(field)}: field '{field}' {what}")
    for section, key, typ, low, high, high_included in NUMBERS:
        field = f'{section}.{key}'
        s[section][key] = number(s[section][key], typ, field, origin(field), low, high, high_included,
                                 (section, key) not in EXCLUSIVE_LOW)
    need(s['objective']['targets'] in TARGETS, 'objective.targets', f'must be one of {TARGETS}')
    cl = s['classifier']
    need(isinstance(cl['hidden_layers'], list) and len(cl['hidden_layers']) <= MAX_HIDDEN_LAYERS and
         all(isinstance(h, int) and not isinstance(h, bool) and 0 < h <= MAX_LAYER_SIZE for h in cl['hidden_layers']),
         'classifier.hidden_layers', f'must be a list of at most {MAX_HIDDEN_LAYERS} integers in 1..{MAX_LAYER_SIZE} '
         f"(may be empty), got {cl['hidden_layers']!r}")
    need(cl['loss'] in ('cross_entropy', 'squared_error'), 'classifier.loss',
         f"must be cross_entropy or squared_error, got {cl['loss']!r}")
    try:
        preprocessing.check_settings(s['preprocessing'])
    except preprocessing.PreprocessingError as e:
        raise SettingsError(f"{origin('preprocessing')}: {e}") from None
    try:
        s['pose_summary'] = pose_summary.check_settings(s['pose_summary'])
    except pose_summary.PoseSummaryError as e:
        raise SettingsError(f"{origin('pose_summary')}: {e}") from None
    try:
        make_neat_config(s['neat_ini'], s['neat_config'])
    except ValueError as e:
        raise SettingsError(str(e)) from None


def positive_classes(n_classes: int, detector_id: int, run_seed: int, targets: str) -> List[int]:
    """The classes a detector's objective separates from the others (a dichotomy, so the bank is a code)."""
    if n_classes == 2:
        return [1]
    if targets == 'one_vs_rest' or (targets == 'mixed' and detector_id < n_classes):
        return [detector_id % n_classes]
    rng = np.random.default_rng([int(run_seed), int(detector_id), 2])
    return sorted(int(c) for c in rng.choice(n_classes, size=n_classes // 2, replace=False))


def objective_rows(y: np.ndarray, fraction: float, run_seed: int, detector_id: int) -> Optional[List[int]]:
    """The training rows a detector's objective is measured on: a seeded, stratified subsample (without
    replacement, at least 2 rows per class) of the given fraction, its own for every detector, or None (all rows)
    for fraction 1. Why: with few classes every detector gets the same dichotomy (with 2 classes exactly the
    same), and on all rows their evolutions converge to copies of one detector; subsampling (bagging) makes each
    detector fit its own view of the data, so the bank keeps more information for the classifier."""
    if float(fraction) >= 1.0:
        return None
    y = np.asarray(y)
    rng = np.random.default_rng([int(run_seed), int(detector_id), 3])
    rows = []
    for c in np.unique(y):
        members = np.flatnonzero(y == c)
        take = min(len(members), max(2, int(round(float(fraction) * len(members)))))
        rows.extend(int(r) for r in rng.choice(members, size=take, replace=False))
    return sorted(rows)


def descriptor_rows(y: np.ndarray, m: int, run_seed: int) -> np.ndarray:
    """A seeded subset of at most m training rows, the same for every detector of the bank, in class-balanced
    round-robin order so every class is represented in the behaviour descriptor."""
    y = np.asarray(y)
    rng = np.random.default_rng([int(run_seed), 1])
    per_class = [rng.permutation(np.flatnonzero(y == c)) for c in np.unique(y)]
    rows = []
    for i in range(max(len(p) for p in per_class)):
        rows.extend(int(p[i]) for p in per_class if i < len(p))
    return np.array(sorted(rows[:m]), dtype=np.int64)


def evolve_bank(X: np.ndarray, y: np.ndarray, settings: Dict, seed: int, workers: int = 1,
                scheduler: Optional[str] = None, checkpoint_dir: Optional[str] = None,
                progress: bool = True, stop_after_generation: Optional[Dict[int, int]] = None) -> Dict:
    """Evolves the bank on preprocessed training inputs X (n, S*S) with integer labels y (0..K-1).

    One task per detector (never one per genome). Returns {'detectors': [result, ...] in id order, 'distinct': n}.
    stop_after_generation ({detector id: generation}) is a test hook that simulates an interruption."""
    from . import parallel
    X = np.ascontiguousarray(X, dtype=np.float64)
    y = np.asarray(y, dtype=np.int64)
    S = settings['substrate']['size']
    if X.ndim != 2 or X.shape[1] != S * S:
        raise ValueError(f'training inputs must be (n, {S * S}) for substrate size {S}, got {X.shape}')
    n_classes = int(y.max()) + 1
    if len(np.unique(y)) < 2:
        raise ValueError('training data holds one class only; detectors need at least two classes to separate')
    plain = {k: v for k, v in settings.items() if k != 'neat_ini'}
    shared = {'X': X, 'y': y, 'settings': plain, 'neat_ini': settings['neat_ini'],
              'descriptor_rows': descriptor_rows(y, int(settings['bank']['descriptor_examples']), seed)}
    if checkpoint_dir:
        os.makedirs(checkpoint_dir, exist_ok=True)
    specs = []
    for d in range(int(settings['bank']['detectors'])):
        spec = {'detector_id': d, 'seed': detector_seed(seed, d),
                'positive_classes': positive_classes(n_classes, d, seed, settings['objective']['targets']),
                'objective_rows': objective_rows(y, float(settings['objective']['sample_fraction']), seed, d),
                'checkpoint_dir': checkpoint_dir}
        if stop_after_generation and d in stop_after_generation:
            spec['stop_after_generation'] = stop_after_generation[d]
        specs.append(spec)
    results = parallel.run_tasks(evolve_detector, shared, specs, workers=workers, scheduler=scheduler,
                                 progress=progress, desc=f'evolving {len(specs)} detectors (seed {seed})')
    results.sort(key=lambda r: r['id'])
    W = np.array([r['weights'] for r in results])
    b = np.array([r['bias'] for r in results])
    distinct = count_distinct(cppn.detector_outputs(W, b, X), float(settings['bank']['distinct_correlation']))
    return {'detectors': results, 'distinct': distinct, 'seed': int(seed)}


def count_distinct(outputs: np.ndarray, max_correlation: float) -> int:
    """Detectors whose outputs on the training data are not near-copies: greedy, in id order, a detector counts
    as distinct when its |Pearson correlation| with every distinct one before it is below max_correlation
    (a constant output counts as a copy of any other constant output)."""
    Y = np.asarray(outputs, dtype=np.float64)
    kept: List[np.ndarray] = []
    constant_seen = False
    for j in range(Y.shape[1]):
        v = Y[:, j] - Y[:, j].mean()
        norm = np.linalg.norm(v)
        if norm < 1e-12:
            if not constant_seen:
                constant_seen = True
                kept.append(None)
            continue
        v = v / norm
        if all(k is None or abs(float(v @ k)) < max_correlation for k in kept):
            kept.append(v)
    return len(kept)


def bank_to_yaml(bank: Dict, settings: Dict, class_names: Sequence[str]) -> str:
    """detectors.yaml text exactly as docs/MODEL_FORMATS.md specifies (floats with repr precision)."""
    doc = {
        'format': DETECTORS_FORMAT, 'version': 1,
        'substrate_size': int(settings['substrate']['size']),
        'preprocessing': dict(preprocessing.check_settings(settings['preprocessing'])),
        'activation': 'tanh',
        'seed': int(bank['seed']),
        'detectors': [{'id': int(r['id']), 'bias': float(r['bias']), 'weights': [float(w) for w in r['weights']],
                       'cppn_nodes': int(r['cppn_nodes']), 'cppn_connections': int(r['cppn_connections']),
                       'fitness': float(r['objective']),
                       'positive_classes': [str(class_names[c]) for c in r['positive_classes']]}
                      for r in bank['detectors']],
    }
    return yaml_text.dump(doc, sort_keys=False, default_flow_style=None, width=1 << 30)


def write_bank(path: str, bank: Dict, settings: Dict, class_names: Sequence[str]) -> None:
    model_files.write_atomically(path, bank_to_yaml(bank, settings, class_names))


class BankError(ValueError):
    """A detectors.yaml that cannot be used; the message names the file and the field."""


def _number(v, path: str, field: str, integer: bool = False):
    """A finite number (and a whole one for `integer`) as the C++ Reader takes it; BankError otherwise."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise BankError(f"{path}: field '{field}': expected a number, got {v!r}")
    if not math.isfinite(v):
        raise BankError(f"{path}: field '{field}': is not finite ({v!r})")
    if integer and (math.floor(v) != v or abs(v) > 2 ** 31 - 1):
        raise BankError(f"{path}: field '{field}': expected an integer in the int range, got {v!r}")
    return int(v) if integer else float(v)


def _required(d: Dict, key: str, path: str, field: str):
    if not isinstance(d, dict):
        raise BankError(f"{path}: field '{field.rsplit('.', 1)[0]}': expected a mapping")
    if key not in d:
        raise BankError(f"{path}: field '{field}': missing")
    return d[key]


def read_bank(path: str) -> Dict:
    """Reads detectors.yaml; returns {'size', 'preprocessing', 'W' (D, S*S), 'b' (D,), 'doc'}. BankError (a
    ValueError) naming the file and field for exactly what the C++ reader (model.cpp loadDetectorBank) refuses:
    test_cross_language_readers feeds both the same files."""
    try:
        doc = model_files.read_versioned(path, DETECTORS_FORMAT)
    except ValueError as e:
        raise BankError(str(e)) from None
    S = _number(_required(doc, 'substrate_size', path, 'substrate_size'), path, 'substrate_size', integer=True)
    if not 1 <= S <= 1024:
        raise BankError(f"{path}: field 'substrate_size': must be in 1..1024 (as the C++ reader), got {S}")
    pre_doc = _required(doc, 'preprocessing', path, 'preprocessing')
    resize = _required(pre_doc, 'resize', path, 'preprocessing.resize')
    norm = _required(pre_doc, 'normalisation', path, 'preprocessing.normalisation')
    if resize != 'inter_area':  # the only resize the C++ recogniser implements
        raise BankError(f"{path}: field 'preprocessing.resize': only 'inter_area' is known, got {resize!r}")
    try:
        pre = preprocessing.check_settings({'resize': resize, 'normalisation': norm})
    except preprocessing.PreprocessingError as e:
        raise BankError(f'{path}: field {e}') from None
    if _required(doc, 'activation', path, 'activation') != 'tanh':
        raise BankError(f"{path}: field 'activation': only 'tanh' is known")
    if 'seed' in doc:
        _number(doc['seed'], path, 'seed', integer=True)
    dets = _required(doc, 'detectors', path, 'detectors')
    if not isinstance(dets, list) or not dets:
        raise BankError(f"{path}: field 'detectors': expected a non-empty list of detectors")
    ids = set()
    for i, d in enumerate(dets):
        field = f'detectors[{i}]'
        det_id = _number(_required(d, 'id', path, f'{field}.id'), path, f'{field}.id', integer=True)
        if det_id in ids:
            raise BankError(f"{path}: field '{field}.id': id {det_id} appears twice")
        ids.add(det_id)
        _number(_required(d, 'bias', path, f'{field}.bias'), path, f'{field}.bias')
        w = _required(d, 'weights', path, f'{field}.weights')
        if not isinstance(w, list) or len(w) != S * S:
            raise BankError(f"{path}: field '{field}.weights': must hold substrate_size^2 = {S * S} numbers")
        for k, v in enumerate(w):
            _number(v, path, f'{field}.weights[{k}]')
    W = np.array([d['weights'] for d in dets], dtype=np.float64)
    b = np.array([d['bias'] for d in dets], dtype=np.float64)
    return {'size': S, 'preprocessing': pre, 'W': W, 'b': b, 'doc': doc}


def bank_outputs(bank_file: Dict, matrices: Sequence[np.ndarray], names: Sequence[str] = None) -> np.ndarray:
    """Detector outputs (n, D) for raw matrices: the shared preprocessing, then tanh(b + W x)."""
    X = preprocessing.preprocess_all(matrices, bank_file['size'], bank_file['preprocessing'], names)
    return cppn.detector_outputs(bank_file['W'], bank_file['b'], X)


def parse_overrides(items: Sequence[str]) -> Dict:
    """['bank.generations=20', ...] -> {'bank': {'generations': 20}} (values parsed as YAML, safe_load)."""
    out: Dict = {}
    for item in items or []:
        key, sep, value = item.partition('=')
        parts = key.split('.')
        if not sep or not all(parts):
            raise SettingsError(f"--set '{item}': expected SECTION.KEY=VALUE")
        node = out
        for depth, p in enumerate(parts[:-1]):
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise SettingsError(f"--set '{item}': '{'.'.join(parts[:depth + 1])}' was set to a value before")
        try:
            node[parts[-1]] = yaml_text.load(value)
        except yaml.YAMLError as e:
            raise SettingsError(f"--set '{item}': the value is not valid YAML ({e})") from None
    return out
