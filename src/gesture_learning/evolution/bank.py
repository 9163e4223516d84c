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
    for k, v in (given or {}).items():
        if k not in defaults:
            raise SettingsError(f"{source}: unknown field '{where}{k}' (known: {sorted(defaults)})")
        if isinstance(defaults[k], dict):
            if not isinstance(v, dict):
                raise SettingsError(f"{source}: field '{where}{k}' must be a mapping")
            out[k] = _merge(defaults[k], v, source, f'{where}{k}.')
        else:
            out[k] = v
    return out


def load_settings(path: Optional[str] = None, overrides: Optional[Dict] = None) -> Dict:
    """Settings dict with defaults, plus 'neat_ini' (the NEAT config text) resolved relative to the file."""
    path = path or DEFAULT_CONFIG
    try:
        with open(path) as f:
            given = yaml.safe_load(f) or {}
    except OSError as e:
        raise SettingsError(f'{path}: cannot open: {e.strerror}') from None
    except yaml.YAMLError as e:
        raise SettingsError(f'{path}: not valid YAML: {e}') from None
    s = _merge(DEFAULTS, given, path)
    if overrides:
        s = _merge(s, overrides, f'{path} (overrides)')
    ini = s['neat_config']
    ini_path = ini if os.path.isabs(ini) else os.path.join(os.path.dirname(os.path.abspath(path)), ini)
    try:
        with open(ini_path) as f:
            s['neat_ini'] = f.read()
    except OSError as e:
        raise SettingsError(f"{path}: field 'neat_config': cannot open {ini_path}: {e.strerror}") from None
    validate(s, path)
    return s


def validate(s: Dict, source: str) -> None:
    def need(cond, field, what):
        if not cond:
            raise SettingsError(f"{source}: field '{field}' {what}")
    sub, bank, nov = s['substrate'], s['bank'], s['novelty']
    need(isinstance(sub['size'], int) and sub['size'] >= 2, 'substrate.size', 'must be an integer >= 2')
    need(0 <= sub['weight_threshold'] < 1, 'substrate.weight_threshold', 'must be in [0, 1)')
    need(sub['max_weight'] > 0, 'substrate.max_weight', 'must be > 0')
    need(int(bank['detectors']) >= 1, 'bank.detectors', 'must be >= 1')
    need(int(bank['generations']) >= 1, 'bank.generations', 'must be >= 1')
    need(int(bank['checkpoint_every']) >= 1, 'bank.checkpoint_every', 'must be >= 1')
    need(0 < float(bank['distinct_correlation']) <= 1, 'bank.distinct_correlation', 'must be in (0, 1]')
    need(int(bank['descriptor_examples']) >= 2, 'bank.descriptor_examples', 'must be >= 2')
    need(int(nov['k']) >= 1, 'novelty.k', 'must be >= 1')
    need(0 <= float(nov['objective_mix']) <= 1, 'novelty.objective_mix', 'must be in [0, 1]')
    need(s['objective']['targets'] in TARGETS, 'objective.targets', f'must be one of {TARGETS}')
    need(0 < float(s['objective']['sample_fraction']) <= 1, 'objective.sample_fraction', 'must be in (0, 1]')
    cl = s['classifier']
    need(isinstance(cl['hidden_layers'], list) and all(isinstance(h, int) and h > 0 for h in cl['hidden_layers']),
         'classifier.hidden_layers', 'must be a list of positive integers (may be empty)')
    need(int(cl['max_iterations']) >= 1, 'classifier.max_iterations', 'must be >= 1')
    need(cl['loss'] in ('cross_entropy', 'squared_error'), 'classifier.loss',
         f"must be cross_entropy or squared_error, got {cl['loss']!r}")
    need(isinstance(cl['l2_penalty'], (int, float)) and not isinstance(cl['l2_penalty'], bool) and cl['l2_penalty'] >= 0,
         'classifier.l2_penalty', 'must be a number >= 0 (0 = no penalty)')
    need(isinstance(cl['noise_copies'], int) and cl['noise_copies'] >= 0, 'classifier.noise_copies',
         'must be an integer >= 0 (0 = no input noise)')
    need(isinstance(cl['noise_std'], (int, float)) and cl['noise_std'] >= 0, 'classifier.noise_std',
         'must be a number >= 0 (input standard deviations)')
    try:
        preprocessing.check_settings(s['preprocessing'])
    except preprocessing.PreprocessingError as e:
        raise SettingsError(f'{source}: {e}') from None
    try:
        s['pose_summary'] = pose_summary.check_settings(s['pose_summary'])
    except pose_summary.PoseSummaryError as e:
        raise SettingsError(f'{source}: {e}') from None
    make_neat_config(s['neat_ini'], s['neat_config'])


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
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=1 << 30)


def write_bank(path: str, bank: Dict, settings: Dict, class_names: Sequence[str]) -> None:
    model_files.write_atomically(path, bank_to_yaml(bank, settings, class_names))


def read_bank(path: str) -> Dict:
    """Reads detectors.yaml; returns {'size', 'preprocessing', 'W' (D, S*S), 'b' (D,), 'doc'}."""
    doc = model_files.read_versioned(path, DETECTORS_FORMAT)
    S = doc.get('substrate_size')
    if not isinstance(S, int) or S < 1:
        raise ValueError(f"{path}: field 'substrate_size' must be a positive integer")
    if doc.get('activation') != 'tanh':
        raise ValueError(f"{path}: field 'activation' must be 'tanh'")
    dets = doc.get('detectors')
    if not isinstance(dets, list) or not dets:
        raise ValueError(f"{path}: field 'detectors' must be a non-empty list")
    for i, d in enumerate(dets):
        if not isinstance(d.get('weights'), list) or len(d['weights']) != S * S:
            raise ValueError(f"{path}: detectors[{i}].weights must hold substrate_size^2 = {S * S} numbers")
    pre = preprocessing.check_settings(doc.get('preprocessing', {}))
    W = np.array([d['weights'] for d in dets], dtype=np.float64)
    b = np.array([d['bias'] for d in dets], dtype=np.float64)
    return {'size': S, 'preprocessing': pre, 'W': W, 'b': b, 'doc': doc}


def bank_outputs(bank_file: Dict, matrices: Sequence[np.ndarray], names: Sequence[str] = None) -> np.ndarray:
    """Detector outputs (n, D) for raw matrices: the shared preprocessing, then tanh(b + W x)."""
    X = preprocessing.preprocess_all(matrices, bank_file['size'], bank_file['preprocessing'], names)
    return cppn.detector_outputs(bank_file['W'], bank_file['b'], X)


def parse_overrides(items: Sequence[str]) -> Dict:
    """['bank.generations=20', ...] -> {'bank': {'generations': 20}} (values parsed as YAML)."""
    out: Dict = {}
    for item in items or []:
        key, sep, value = item.partition('=')
        if not sep or not key:
            raise SettingsError(f"--set '{item}': expected SECTION.KEY=VALUE")
        node = out
        parts = key.split('.')
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = yaml.safe_load(value)
    return out
