"""The detector bank: settings, one evolution task per detector (local processes or Dask), detectors.yaml.

Settings come from config/evolution.yaml, declared once in EVOLUTION (key, type, default, unit, range; the table
in docs/EVOLUTION.md is EVOLUTION.table()); `load_settings` fills in the defaults and refuses unknown keys, wrong
types and values out of range with a message naming the file (or --set) and the key.
"""
import math
import os
from typing import Dict, List, Optional, Sequence

import numpy as np
import yaml

from .. import classifier, model_files, pose_summary, preprocessing
from . import cppn
from .evolve import detector_seed, evolve_detector, make_neat_config
from gesture_learning import package_paths, settings, yaml_text
from gesture_learning.settings import Group, Range, Setting, closed, closed_open, open_closed

DETECTORS_FORMAT = 'gesture_learning/detectors'
DEFAULT_CONFIG = 'config/evolution.yaml'   # the package's own (package_paths: source tree or install space)

# Upper bounds: substrate.size as the C++ detector reader (model.cpp, substrate_size 1..1024; evolution needs >= 2
# points per axis); pose_summary.time_bins as pose_summary.MAX_TIME_BINS; rprop_dw0 as RpropSoftmaxMLP.STEP_MAX;
# the other caps are far beyond any useful value and keep a typo from taking the machine (memory: detectors x S^2
# weights, archive x descriptor, copies x examples; time: generations, iterations). Checked, and converted to
# their types, before anything is sized by them (a substrate of 2000 took all memory, 100 000 time bins ran for
# ever, 'abc' gave a traceback).
# classifier.validation_folds 3 and noise_std 0.3 are what the shipped models (models/*) were trained with
# (scripts/train_classifier read config/evolution.yaml); classifier.train no longer has fallbacks of its own.
MAX_HIDDEN_LAYERS, MAX_LAYER_SIZE = 16, 4096
TARGETS = ('mixed', 'one_vs_rest', 'random_halves')
EVOLUTION = Group('evolution', [
    Setting('substrate.size', 'int', 10, 'cells', closed(2, 1024), 'S: detectors see S x S affinity matrices '
            '(S*S inputs -> 1 tanh output); 10 as in the thesis'),
    Setting('substrate.weight_threshold', 'float', 0.2, '', closed_open(0, 1), '|CPPN output| <= this expresses no '
            'connection (HyperNEAT)'),
    Setting('substrate.max_weight', 'float', 1.0, '', open_closed(0, 1e6), 'expressed weights are scaled into '
            '[-max_weight, max_weight]'),
    Setting('preprocessing.resize', 'text', 'inter_area', choices=preprocessing.RESIZE_METHODS, doc='N x N -> S x S '
            'with cv2.INTER_AREA, or none (then every matrix must be S x S); written into detectors.yaml'),
    Setting('preprocessing.normalisation', 'text', 'minmax', choices=preprocessing.NORMALISATIONS,
            doc='per-matrix (m - min) / (max - min), or none'),
    Setting('neat_config', 'text', 'cppn_neat.ini', doc='neat-python config of the CPPN genomes, relative to the '
            'settings file'),
    Setting('bank.detectors', 'int', 50, 'count', closed(1, 10_000), 'detectors in the bank, one evolution each '
            '(50 as in the thesis)'),
    Setting('bank.generations', 'int', 60, 'count', closed(1, 100_000), 'generations per detector evolution'),
    Setting('bank.checkpoint_every', 'int', 10, 'generations', closed(1, 100_000), 'JSON checkpoint of each '
            'evolution every this many generations'),
    Setting('bank.distinct_correlation', 'float', 0.98, '', open_closed(0, 1), 'two detectors are copies when '
            '|corr| of their training outputs >= this'),
    Setting('bank.descriptor_examples', 'int', 120, 'count', closed(2, 100_000), 'training examples in the '
            'behaviour descriptor (class-balanced, seeded)'),
    Setting('novelty.k', 'int', 15, 'count', closed(1, 10_000), 'nearest neighbours (population + archive) whose '
            'mean distance is the novelty'),
    Setting('novelty.archive_threshold', 'float', 0.05, '', open_closed(0, 1e6), 'initial rho_min: RMS descriptor '
            'distance above which a genome enters the archive'),
    Setting('novelty.lower_after', 'int', 5, 'generations', closed(1, 100_000), 'rho_min *= lower_factor after this '
            'many generations without an archive entry'),
    Setting('novelty.lower_factor', 'float', 0.95, '', Range(0, 1, True, True), 'Lehman & Stanley: -5 %'),
    Setting('novelty.raise_above', 'int', 4, 'count', closed(0, 100_000), 'rho_min *= raise_factor when more than '
            'this many enter in one generation'),
    Setting('novelty.raise_factor', 'float', 1.2, '', open_closed(1, 1e6), 'Lehman & Stanley: +20 %'),
    Setting('novelty.archive_max_size', 'int', 300, 'descriptors', closed(1, 100_000), 'oldest entries leave beyond '
            'this'),
    Setting('novelty.objective_mix', 'float', 0.8, '', closed(0, 1), 'fitness = (1 - mix) * novelty / max novelty + '
            'mix * objective; 0 = pure novelty'),
    Setting('objective.targets', 'text', 'mixed', choices=TARGETS, doc="the classes a detector's objective separates "
            '(Fisher ratio, positive classes vs the rest): mixed = detectors 0..K-1 one class each, then seeded '
            'random halves'),
    Setting('objective.sample_fraction', 'float', 1.0, '', open_closed(0, 1), 'fraction of the training rows (per '
            "class, seeded, at least 2 each) a detector's objective is measured on, its own per detector (bagging); "
            '1 = all rows'),
    Setting('classifier.kind', 'text', 'rprop_mlp', choices=tuple(classifier.KINDS), doc='which classifier is '
            'trained (docs/MODEL_FORMATS.md): rprop_mlp = the thesis\' Rprop network (the settings below up to '
            'noise_std); lda = shrinkage LDA (scikit-learn, Ledoit-Wolf), a linear decision function; dtw_kernel = '
            'logistic regression over DTW similarities to training sequences (needs sequences/; the dtw_ settings)'),
    Setting('classifier.lda_inputs', 'text', 'detectors_and_pose_summary', choices=classifier.LDA_INPUTS,
            doc='lda only: its inputs, the detector outputs and the pose summary (those of rprop_mlp) or the pose '
            'summary alone'),
    Setting('classifier.loss', 'text', 'cross_entropy', choices=('cross_entropy', 'squared_error'),
            doc="cross_entropy: softmax outputs, L2 penalty, gesture_learning's iRprop-; squared_error: OpenCV "
            "ANN_MLP's RPROP, no penalty"),
    Setting('classifier.l2_penalty', 'float', 1.0, 'per weight^2', closed(0, 1e12), 'cross_entropy only: loss = sum '
            'of -log p(class) + l2_penalty / 2 * sum of squared weights (inputs standardised)'),
    Setting('classifier.hidden_layers', 'ints', [32], 'neurons', closed(1, MAX_LAYER_SIZE), 'hidden layer sizes '
            f'(at most {MAX_HIDDEN_LAYERS}; may be empty); the thesis 300-300 overfits 20-80 examples/class'),
    Setting('classifier.max_iterations', 'int', 300, 'iterations', closed(1, 1_000_000), 'RPROP iterations '
            '(full-batch epochs); the thesis: plateau after ~100'),
    Setting('classifier.epsilon', 'float', 1.0e-6, '', closed(0, 1), 'stop when the training error changes less '
            'than this'),
    Setting('classifier.rprop_dw0', 'float', 0.1, '', open_closed(0, 50), 'initial RPROP step (OpenCV default)'),
    Setting('classifier.curve_every', 'int', 10, 'iterations', closed(1, 1_000_000), 'training accuracy recorded '
            'every this many iterations (training curve)'),
    Setting('classifier.alpha', 'float', 1.0, '', open_closed(0, 1e6), 'SIGMOID_SYM slope of the hidden layers'),
    Setting('classifier.beta', 'float', 1.0, '', open_closed(0, 1e6), 'SIGMOID_SYM amplitude of the hidden layers'),
    Setting('classifier.validation_folds', 'int', 3, 'folds', closed(0, 100), 'RPROP iterations (rprop_mlp), '
            'sigma and C (dtw_kernel) chosen by stratified CV inside the training data (0 = max_iterations; '
            'dtw_kernel: sigma = the median distance, C = 1)'),
    Setting('classifier.dtw_frames', 'int', 20, 'frames', closed(2, 10_000), 'dtw_kernel: every sequence (and '
            'prototype) resampled to this many frames (cv2.resize INTER_AREA) before DTW: the cost per prototype '
            'goes with its square'),
    Setting('classifier.dtw_band_fraction', 'float', 0.2, '', open_closed(0, 1), 'dtw_kernel: Sakoe-Chiba band '
            'of its DTW, as a fraction of the length (the DTW-1NN baseline: 0.2)'),
    Setting('classifier.dtw_prototypes_per_class', 'int', 0, 'sequences', closed(0, 100_000), 'dtw_kernel: '
            'training sequences kept as prototypes, per class (greedy medoids); 0 = every training sequence'),
    Setting('classifier.dtw_pose_summary', 'bool', False, doc='dtw_kernel: the logistic regression also reads the '
            "standardised pose summary (section pose_summary) beside the similarities: where the arms are, which "
            "the per-frame distances of standardised columns weigh little"),
    Setting('classifier.noise_copies', 'int', 0, 'copies', closed(0, 1000), 'input noise, the only weight penalty '
            'squared_error has: also train on this many jittered copies of every example (0 = off)'),
    Setting('classifier.noise_std', 'float', 0.3, "input's std", closed(0, 1e6), "the jitter's standard deviation, "
            "in units of each input's std over the training data"),
    Setting('pose_summary.time_bins', 'int', 3, 'bins', closed(0, pose_summary.MAX_TIME_BINS), 'equal stretches of '
            'the segment, one mean position per vertex each; 0 = detectors only (the thesis\' classifier inputs; '
            'also for matrix-only datasets such as digits)'),
    Setting('pose_summary.vertices', 'texts', ['left_elbow', 'right_elbow', 'left_hand', 'right_hand'],
            doc='body vertices summarised (x, y in head heights each)'),
    Setting('pose_summary.spread', 'bool', True, 'head heights', doc="also each coordinate's standard deviation per "
            'bin (how far the vertex moves there: a quick raise that holds vs a slower, higher one; a wave)'),
])
# (section, key, int or float) of every number, for the tests that walk them
NUMBERS = tuple((st.key.split('.')[0], st.key.split('.')[1], int if st.type == 'int' else float)
                for st in EVOLUTION.settings if st.type in ('int', 'float'))


SettingsError = settings.SettingsError


def _fields(tree: Dict, where: str = '') -> set:
    """The dotted field names of a nested mapping ({'bank': {'detectors': 3}} -> {'bank.detectors'})."""
    out = set()
    for k, v in (tree or {}).items():
        out |= _fields(v, f'{where}{k}.') if isinstance(v, dict) else {f'{where}{k}'}
    return out


def load_settings(path: Optional[str] = None, overrides: Optional[Dict] = None) -> Dict:
    """Settings dict with defaults, plus 'neat_ini' (the NEAT config text) resolved relative to the file.
    Errors name the file, or '--set' for a field that an override gave. The file is read as YAML 1.2
    (yaml_text.load): no launch file loads it as ROS parameters."""
    path = path or package_paths.path(DEFAULT_CONFIG)
    given = settings.load_yaml(path)
    if given is not None and not isinstance(given, dict):
        raise SettingsError(f'{path}: the file must be a mapping, got {type(given).__name__}')
    s = EVOLUTION.read(given, path)
    overridden = _fields(overrides)
    if overrides:
        s = EVOLUTION.read(overrides, '--set', base=s)
    ini = s['neat_config']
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


def validate(s: Dict, source: str, overridden: Sequence[str] = ()) -> None:
    """What the declarations (EVOLUTION) cannot say: the number of hidden layers, the pose summary's vertex names,
    the NEAT config; SettingsError names `source`, or '--set' for the fields in `overridden`."""
    def origin(field):   # a field, or a section whose fields were checked elsewhere (pose_summary)
        given = any(f == field or f.startswith(field + '.') or field.startswith(f + '.') for f in overridden)
        return '--set' if given else source

    cl = s['classifier']
    if len(cl['hidden_layers']) > MAX_HIDDEN_LAYERS:
        raise SettingsError(f"{origin('classifier.hidden_layers')}: field 'classifier.hidden_layers' must be a list "
                            f"of at most {MAX_HIDDEN_LAYERS} integers in 1..{MAX_LAYER_SIZE} (may be empty), got "
                            f"{cl['hidden_layers']!r}")
    try:
        s['pose_summary'] = pose_summary.check_settings(s['pose_summary'])
    except pose_summary.PoseSummaryError as e:
        raise SettingsError(f"{origin('pose_summary')}: {e}") from None
    if cl['kind'] == 'lda' and cl['lda_inputs'] == 'pose_summary' and not pose_summary.size(s['pose_summary']):
        raise SettingsError(f"{origin('classifier.lda_inputs')}: field 'classifier.lda_inputs' is pose_summary, but "
                            f"pose_summary.time_bins is 0: there is no pose summary to classify")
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
