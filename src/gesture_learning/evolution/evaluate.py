"""Honest evaluation of detectors + classifier on a dataset folder, beside simple baselines of the same run.

Protocols: loo (retrain everything for every held-out example), kfold:K (stratified), split:F (stratified train
fraction F), given (the dataset's split column). Each seed re-draws the folds/split (not loo/given) and re-seeds
evolution and training; the test part of a fold never reaches evolution, classifier training or model choice.
"""
import copy
import json
import os
import sys
import time
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import scipy.stats
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import LeaveOneOut, StratifiedKFold, StratifiedShuffleSplit
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from tqdm import tqdm

from .. import baselines as baselines_mod
from .. import classifier, datasets, pose_summary, preprocessing
from . import bank as bank_mod
from . import cppn


class EvaluationError(ValueError):
    """Bad dataset or protocol for evaluation; the message says what and where."""


def parse_protocol(p: str) -> Tuple[str, float]:
    if p == 'loo':
        return 'loo', 0
    if p == 'given':
        return 'given', 0
    kind, _, arg = p.partition(':')
    try:
        if kind == 'kfold' and int(arg) >= 2:
            return 'kfold', int(arg)
        if kind == 'split' and 0 < float(arg) < 1:
            return 'split', float(arg)
    except ValueError:
        pass
    raise EvaluationError(f"--protocol '{p}': use loo, kfold:K (K >= 2), split:F (0 < F < 1) or given")


def load(folder: str, labels_csv: Optional[str] = None) -> datasets.Dataset:
    """Reads and checks a dataset for training: at least two classes, at least two examples."""
    ds = datasets.read_dataset(folder, labels_csv)
    if len(ds.class_names) < 2:
        raise EvaluationError(f"{labels_csv or os.path.join(folder, 'labels.csv')}: one class only "
                              f"('{ds.class_names[0]}'); detectors and classifier need at least two classes")
    return ds


def folds(kind: str, arg, y: np.ndarray, splits: List[str], seed: int, source: str):
    idx = np.arange(len(y))
    counts = np.bincount(y)
    if kind == 'loo':
        if counts.min() < 2:
            raise EvaluationError(f'{source}: loo needs >= 2 examples of every class (a held-out example\'s class '
                                  f'must stay in training)')
        return [(tr, te) for tr, te in LeaveOneOut().split(idx)]
    if kind == 'kfold':
        if counts.min() < arg:
            raise EvaluationError(f'{source}: kfold:{arg} needs >= {arg} examples of every class; '
                                  f'the smallest class has {counts.min()}')
        return list(StratifiedKFold(arg, shuffle=True, random_state=seed).split(idx, y))
    if kind == 'split':
        n_train = int(round(arg * len(y)))
        if n_train < len(counts) or len(y) - n_train < len(counts):
            raise EvaluationError(f'{source}: split:{arg} leaves fewer training or test examples than classes')
        return list(StratifiedShuffleSplit(1, train_size=arg, random_state=seed).split(idx, y))
    tr = np.array([i for i, s in enumerate(splits) if s == 'train'])
    te = np.array([i for i, s in enumerate(splits) if s == 'test'])
    if not len(tr) or not len(te):
        raise EvaluationError(f"{source}: protocol 'given' needs a split column with both 'train' and 'test' rows")
    return [(tr, te)]


def _read_sequences(folder: str, files: List[str]) -> Optional[List[np.ndarray]]:
    """The feature-graph sequences of `files` (those of the labels in use, so a --labels subset has its own), or None
    when the folder has no sequences/ (a matrix-only dataset). Raises DatasetError naming a bad file."""
    if not os.path.isdir(os.path.join(folder, 'sequences')):
        return None
    return baselines_mod.read_sequences(folder, files)


def load_pose_summaries(folder: str, files: List[str], settings: Dict,
                        sequences: Optional[List[np.ndarray]] = None) -> Optional[np.ndarray]:
    """(n, P) pose summaries of the sequences of `files` (read here unless the caller has them), or None when
    settings['pose_summary'] has time_bins 0. Raises EvaluationError naming a missing or bad file."""
    ps = settings['pose_summary']
    if not pose_summary.size(ps):
        return None
    paths = [baselines_mod.sequence_path(folder, f) for f in files]
    try:
        if sequences is None:
            sequences = _read_sequences(folder, files)
        if sequences is None:
            raise EvaluationError(f"{folder}: no sequences/ folder, but pose_summary.time_bins is {ps['time_bins']}: "
                                  f"the pose summary needs the feature-graph sequences (for a matrix-only dataset "
                                  f"such as digits, use --set pose_summary.time_bins=0)")
        return pose_summary.summarise_all(sequences, ps, paths)
    except (datasets.DatasetError, pose_summary.PoseSummaryError) as e:
        raise EvaluationError(str(e)) from None


def refuse_sequence_kinds(folder: str, settings: Dict, matrix_only: bool) -> None:
    """EvaluationError naming the folder and the field classifier.kind when the kind classifies the feature-graph
    sequences (classifier.needs_sequences: dtw_kernel) and the folder has none (a matrix-only dataset)."""
    kind = settings['classifier']['kind']
    if matrix_only and classifier.needs_sequences(kind):
        raise EvaluationError(f"{folder}: no sequences/ folder (a matrix-only dataset), but field 'classifier.kind' "
                              f"is {kind}, which classifies the feature-graph sequences themselves; choose a kind "
                              f"that reads the detector outputs (e.g. --set classifier.kind=rprop_mlp)")


def matrix_only_inputs(folder: str, settings: Dict, matrix_only: bool) -> Tuple[Dict, Optional[str]]:
    """The settings to run on `folder`, and the one line that says why they differ (or None). A matrix-only dataset
    (affinity matrices without sequences/, like the thesis' published data and the digits) cannot give the pose
    summary: with the declared default pose summary the run falls back to the detector outputs alone (the thesis'
    inputs) and says so; a pose summary asked for otherwise, or a classifier kind that reads the pose summary alone,
    is refused with the reason."""
    refuse_sequence_kinds(folder, settings, matrix_only)
    ps = settings['pose_summary']
    if not matrix_only or not pose_summary.size(ps):
        return settings, None
    c = settings['classifier']
    if c.get('kind') == 'lda' and c.get('lda_inputs') == 'pose_summary':
        raise EvaluationError(f"{folder}: no sequences/ folder (a matrix-only dataset), but classifier.kind lda with "
                              f"lda_inputs pose_summary reads the pose summary alone, which needs the feature-graph "
                              f"sequences")
    if ps['time_bins'] != bank_mod.EVOLUTION.default('pose_summary.time_bins'):
        return settings, None    # asked for on purpose: load_pose_summaries refuses it, naming the setting
    out = copy.deepcopy(settings)
    out['pose_summary']['time_bins'] = 0
    return out, (f'{folder} has no sequences/ folder (a matrix-only dataset): no pose summary, the classifier reads '
                 f'the detector outputs alone (pose_summary.time_bins 0)')


# The baselines of every run, in the order they are reported ('linear_pose_summary' and 'lda_pose_summary' only when
# there is a pose summary, 'dtw_1nn' only when the folder has feature-graph sequences).
BASELINES = ('knn1', 'linear', 'linear_pose_summary', 'lda_pose_summary', 'dtw_1nn')


def paired_comparison(recogniser_right: Sequence[bool], baseline_right: Sequence[bool]) -> Dict:
    """McNemar's exact test on the same test examples: how many only the baseline got right, how many only the
    recogniser, and the two-sided binomial p-value of that split under 'equally good' (1.0 when no example
    differs). Per fold seed: across seeds the same examples come back, so the seeds are not independent draws."""
    a = np.asarray(recogniser_right, dtype=bool)
    b = np.asarray(baseline_right, dtype=bool)
    if a.shape != b.shape:
        raise ValueError(f'paired comparison: {a.size} recogniser results but {b.size} baseline results')
    only_baseline, only_recogniser = int((~a & b).sum()), int((a & ~b).sum())
    n = only_baseline + only_recogniser
    p = float(scipy.stats.binomtest(only_baseline, n, 0.5).pvalue) if n else 1.0
    return {'only_baseline_right': only_baseline, 'only_recogniser_right': only_recogniser, 'p_value': p}


def _summary(per_seed: List[float]) -> Dict:
    a = np.asarray(per_seed, dtype=np.float64)
    return {'mean': float(a.mean()), 'std': float(a.std()), 'per_seed': [float(v) for v in a]}


def evaluate(folder: str, protocol: str, n_seeds: int, settings: Dict, labels_csv: Optional[str] = None,
             workers: int = 1, scheduler: Optional[str] = None, figures: Optional[str] = None,
             progress: bool = True, first_seed: int = 0) -> Dict:
    t0 = time.time()
    kind, arg = parse_protocol(protocol)
    if n_seeds < 1:
        raise EvaluationError('--seeds must be >= 1')
    ds = load(folder, labels_csv)
    source = labels_csv or os.path.join(folder, 'labels.csv')
    names = ds.class_names
    y = np.array([names.index(l) for l in ds.labels], dtype=np.int64)
    S = settings['substrate']['size']
    try:
        X = preprocessing.preprocess_all(ds.matrices, S, settings['preprocessing'],
                                         [os.path.join(folder, f) for f in ds.files])
    except preprocessing.PreprocessingError as e:
        raise EvaluationError(f'{folder}: {e}') from None
    # Read once, for the DTW baseline and the pose summary. A bad sequence file only skips the baseline (with the
    # reason) unless the pose summary needs it: then load_pose_summaries reads it again and stops with the error.
    try:
        sequences = _read_sequences(folder, ds.files)
        dtw_note = None if sequences is not None else f'{folder}: no sequences/ folder (feature-graph sequences)'
    except datasets.DatasetError as e:
        sequences, dtw_note = None, str(e)
    settings, inputs_note = matrix_only_inputs(folder, settings,
                                               not os.path.isdir(os.path.join(folder, 'sequences')))
    if inputs_note and progress:
        print(f'evaluate_dataset: {inputs_note}', file=sys.stderr)
    P = load_pose_summaries(folder, ds.files, settings, sequences)
    # DTW-1NN has no training: every pair's distance once, and each fold's neighbours looked up in it (the folds of
    # all seeds reuse the same pairs)
    dtw = None if sequences is None else baselines_mod.dtw_distance_matrix(sequences)
    K = len(names)
    cm = np.zeros((K, K), dtype=np.int64)
    acc, distinct, objectives = [], [], []
    base_acc = {name: [] for name in BASELINES}
    paired = {name: [] for name in BASELINES}
    first = None
    for si in range(n_seeds):
        seed = first_seed + si
        fl = folds(kind, arg, y, ds.splits, seed, source)
        hits = {name: [] for name in ('recogniser',) + BASELINES}   # per test example, in test order: right?
        fold_bar = tqdm(fl, desc=f'seed {seed}: {len(fl)} folds ({protocol})', unit='fold', leave=False,
                        disable=not progress or len(fl) == 1)
        for fi, (tr, te) in enumerate(fold_bar):
            run_seed = seed * 1000 + fi
            bk = bank_mod.evolve_bank(X[tr], y[tr], settings, run_seed, workers=workers, scheduler=scheduler,
                                      progress=progress and len(fl) == 1)
            W = np.array([r['weights'] for r in bk['detectors']])
            b = np.array([r['bias'] for r in bk['detectors']])
            F_tr = pose_summary.classifier_inputs(cppn.detector_outputs(W, b, X[tr]), None if P is None else P[tr])
            F_te = pose_summary.classifier_inputs(cppn.detector_outputs(W, b, X[te]), None if P is None else P[te])
            watch = (F_te, y[te]) if first is None else None
            seq_tr = seq_te = None
            if classifier.needs_sequences(settings['classifier']['kind']):
                if sequences is None:   # a bad sequence file (refuse_sequence_kinds caught a missing folder)
                    raise EvaluationError(f"field 'classifier.kind' {settings['classifier']['kind']} needs the "
                                          f"feature-graph sequences: {dtw_note}")
                seq_tr, seq_te = [sequences[i] for i in tr], [sequences[i] for i in te]
            model, curve = classifier.train(F_tr, y[tr], names, settings['classifier'], run_seed, watch=watch,
                                            pose_summary_settings=settings['pose_summary'], sequences=seq_tr)
            pred = classifier.predict_proba(model, F_te, sequences=seq_te).argmax(1)
            for t, p in zip(y[te], pred):
                cm[t, p] += 1
            hits['recogniser'] += list(pred == y[te])
            distinct.append(bk['distinct'])
            objectives.append(float(np.mean([r['objective'] for r in bk['detectors']])))
            if first is None:
                first = {'bank': bk, 'W': W, 'curve': curve, 'seed': run_seed}
            def right(model, A):   # per test example of the fold: did `model`, trained on A's training rows, get it?
                return list(model.fit(A[tr], y[tr]).predict(A[te]) == y[te])

            hits['knn1'] += right(KNeighborsClassifier(1), X)
            hits['linear'] += right(make_pipeline(StandardScaler(), LogisticRegression(max_iter=5000)), X)
            if P is not None:    # what the pose summary alone carries, to see what the detectors add
                hits['linear_pose_summary'] += right(
                    make_pipeline(StandardScaler(), LogisticRegression(max_iter=5000)), P)
                # A generative linear model on the same numbers: with 16 examples per class it uses them better than
                # the discriminative ones (docs/EVOLUTION.md, "The summary holds it"); Ledoit-Wolf shrinkage, since
                # the pooled covariance of ~50 numbers from ~160 examples is near singular
                hits['lda_pose_summary'] += right(
                    make_pipeline(StandardScaler(), LinearDiscriminantAnalysis(solver='lsqr', shrinkage='auto')), P)
            if dtw is not None:      # nearest training sequence; ties to the earlier one, as dtw_1nn_predict
                nearest = np.asarray(tr)[dtw[np.ix_(te, tr)].argmin(axis=1)]
                hits['dtw_1nn'] += list(y[nearest] == y[te])
        acc.append(float(np.mean(hits['recogniser'])))
        for name in BASELINES:
            if hits[name]:
                base_acc[name].append(float(np.mean(hits[name])))
                paired[name].append(paired_comparison(hits['recogniser'], hits[name]))
        if progress:
            print(f"[evaluate] seed {seed}: accuracy {acc[-1]:.4f}  1-NN {base_acc['knn1'][-1]:.4f}  "
                  f"linear {base_acc['linear'][-1]:.4f}", flush=True)
    per_class = {names[i]: float(cm[i, i] / cm[i].sum()) if cm[i].sum() else None for i in range(K)}
    baselines = {}
    for name in BASELINES:
        if base_acc[name]:
            baselines[name] = dict(_summary(base_acc[name]), paired_per_seed=paired[name])
    if 'dtw_1nn' not in baselines:
        baselines['dtw_1nn'] = {'skipped': dtw_note}
    result = {
        'dataset': os.path.abspath(folder), 'protocol': protocol, 'seeds': n_seeds, 'first_seed': first_seed,
        'examples': len(y), 'class_names': names, 'inputs_note': inputs_note,
        'accuracy_mean': float(np.mean(acc)), 'accuracy_std': float(np.std(acc)),
        'accuracy_per_seed': [float(a) for a in acc],
        'per_class_accuracy': per_class, 'confusion': cm.tolist(), 'baselines': baselines,
        'baselines_input': f'the preprocessed {S}x{S} matrices the detectors see (flattened)',
        'detectors': int(settings['bank']['detectors']),
        'detectors_distinct_mean': float(np.mean(distinct)), 'detectors_distinct_min': int(np.min(distinct)),
        'detector_objective_mean': float(np.mean(objectives)),
        'objective_mix': float(settings['novelty']['objective_mix']),
        'substrate_size': S, 'generations': int(settings['bank']['generations']),
        'pose_summary': settings['pose_summary'],
        'classifier_kind': settings['classifier']['kind'],
        'classifier_layers': [int(settings['bank']['detectors']) + pose_summary.size(settings['pose_summary'])]
        + list(settings['classifier']['hidden_layers']) + [K],
        'workers': workers, 'scheduler': None if scheduler is None else str(scheduler),
        'wall_time_s': round(time.time() - t0, 1),
    }
    if figures:
        result['figures'] = write_figures(figures, first, names, cm, S, protocol)
    return result


def write_figures(folder: str, first: Dict, names, cm, S: int, protocol: str) -> List[str]:
    from ..reports import evolution_plots as plots
    os.makedirs(folder, exist_ok=True)
    paths = [os.path.join(folder, n) for n in ('evolution_fitness.png', 'evolution_cppn_growth.png',
                                               'detector_heatmaps.png', 'classifier_training.png',
                                               'confusion.png')]
    dets = first['bank']['detectors']
    plots.fitness_over_generations(dets, paths[0], f'{len(dets)} detector evolutions (seed {first["seed"]})')
    plots.cppn_growth(dets, paths[1])
    plots.detector_heatmaps(first['W'], S, paths[2])
    plots.training_curve(first['curve'], paths[3], f'RPROP classifier (seed {first["seed"]})')
    plots.confusion(cm, names, paths[4], f'{protocol}, summed over seeds')
    return paths


def write_json(path: str, result: Dict) -> None:
    """Writes the result; the folder must exist (OSError otherwise): no folders are made for a mistyped path."""
    with open(path, 'w') as f:
        json.dump(result, f, indent=2)
        f.write('\n')
