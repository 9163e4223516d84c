"""The C++ recogniser (tool classify_dataset) against an independent numpy reading of docs/MODEL_FORMATS.md on the
same model files and matrices: preprocessing (cv2 INTER_AREA + minmax), detectors, classifier, softmax."""
import math
import os
import subprocess

import cv2
import numpy as np
import pytest
import yaml

from gesture_learning.datasets import read_dataset
from package_tools import find_tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, 'test', 'data', 'recognition')
TOOL = find_tool('classify_dataset')


def reference_probabilities(matrix, det, clf):
    y = reference_detector_outputs(matrix, det)
    v = np.array([a for a, _ in clf['input_scale']]) * y + np.array([b for _, b in clf['input_scale']])
    for layer in clf['layers']:
        u = np.array(layer['weights']) @ v + np.array(layer['bias'])
        if layer['activation'] == 'identity':
            v = u
            continue
        a, b = layer['alpha'], layer['beta']
        v = b * (1 - np.exp(-a * u)) / (1 + np.exp(-a * u))
    o = np.array([a for a, _ in clf['output_scale']]) * v + np.array([b for _, b in clf['output_scale']])
    t = clf['probabilities']['temperature'] * o
    e = np.exp(t - t.max())
    return e / e.sum()


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_cpp_recogniser_matches_numpy_reference():
    dataset = os.path.join(DATA, 'tiny_dataset')
    det_path, clf_path = os.path.join(DATA, 'detectors.yaml'), os.path.join(DATA, 'classifier.yaml')
    with open(det_path) as f:
        det = yaml.safe_load(f)
    with open(clf_path) as f:
        clf = yaml.safe_load(f)
    out = subprocess.run([TOOL, dataset, det_path, clf_path], capture_output=True, text=True, check=True)
    rows = [line.split(',') for line in out.stdout.strip().splitlines()]
    assert rows[0] == ['file', 'label', 'predicted', 'p_hit', 'p_hug']
    ds = read_dataset(dataset)
    assert [r[0] for r in rows[1:]] == ds.files
    for row, matrix in zip(rows[1:], ds.matrices):
        assert matrix.shape[0] != det['substrate_size']  # the resize is exercised
        ref = reference_probabilities(matrix, det, clf)
        cpp = np.array([float(p) for p in row[3:]])
        np.testing.assert_allclose(cpp, ref, atol=1e-6)
        assert row[2] == clf['class_names'][int(np.argmax(ref))]


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_cpp_recogniser_refuses_a_model_of_another_size(tmp_path):
    with open(os.path.join(DATA, 'detectors.yaml')) as f:
        det = yaml.safe_load(f)
    det['substrate_size'] = 5  # the weights are for 4 x 4
    bad = tmp_path / 'detectors.yaml'
    bad.write_text(yaml.safe_dump(det))
    out = subprocess.run([TOOL, os.path.join(DATA, 'tiny_dataset'), str(bad), os.path.join(DATA, 'classifier.yaml')],
                         capture_output=True, text=True)
    assert out.returncode == 1
    assert 'another substrate size' in out.stderr and str(bad) in out.stderr


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_cpp_recogniser_reads_a_cross_entropy_classifier(tmp_path):
    """The default classifier (linear output layer, t = 1) as trained by gesture_learning.classifier, read by C++."""
    from gesture_learning import classifier
    from gesture_learning.evolution import bank
    with open(os.path.join(DATA, 'detectors.yaml')) as f:
        det = yaml.safe_load(f)
    with open(os.path.join(DATA, 'classifier.yaml')) as f:
        old = yaml.safe_load(f)
    rng = np.random.default_rng(5)
    F = rng.normal(size=(24, old['inputs']))
    y = (F[:, 0] > 0).astype(int)
    s = dict(bank.load_settings(None)['classifier'], max_iterations=30, validation_folds=0, loss='cross_entropy')
    model, _ = classifier.train(F, y, old['class_names'], s, seed=3)
    assert model['layers'][-1]['activation'] == 'identity'
    path = tmp_path / 'classifier.yaml'
    classifier.write(str(path), model)
    out = subprocess.run([TOOL, os.path.join(DATA, 'tiny_dataset'), os.path.join(DATA, 'detectors.yaml'), str(path)],
                         capture_output=True, text=True, check=True)
    lines = out.stdout.strip().splitlines()
    clf = classifier.read(str(path))
    assert lines[0].split(',') == ['file', 'label', 'predicted'] + [f'p_{n}' for n in clf['class_names']]
    rows = [line.split(',') for line in lines[1:]]
    ds = read_dataset(os.path.join(DATA, 'tiny_dataset'))
    # one row per matrix, in labels.csv order: without this a header-only output would compare nothing
    assert [r[0] for r in rows] == ds.files, out.stdout
    for row, matrix in zip(rows, ds.matrices, strict=True):
        ref = reference_probabilities(matrix, det, clf)
        np.testing.assert_allclose([float(p) for p in row[3:]], ref, atol=1e-6)
        assert row[2] == clf['class_names'][int(np.argmax(ref))]


def reference_detector_outputs(matrix, det):
    """The detector outputs of docs/MODEL_FORMATS.md by numpy and cv2 (as reference_probabilities computes them)."""
    s = det['substrate_size']
    m = np.asarray(matrix, dtype=np.float32)
    if m.shape[0] != s:
        m = cv2.resize(m, (s, s), interpolation=cv2.INTER_AREA)
    lo, hi = float(m.min()), float(m.max())
    m = np.zeros_like(m) if not hi - lo > 1e-6 else (m - np.float32(lo)) / np.float32(hi - lo)
    x = m.astype(np.float64).ravel()
    return np.array([math.tanh(d['bias'] + float(np.dot(d['weights'], x))) for d in det['detectors']])


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
@pytest.mark.parametrize('names', [['hit', 'hug'], ['hit', 'hug', 'wave']])
@pytest.mark.parametrize('inputs_from', ['detectors_and_pose_summary', 'pose_summary'])
def test_cpp_lda_matches_sklearn_predict_proba(tmp_path, names, inputs_from):
    """Kind lda: scikit-learn trains it; classify_dataset (C++, makeClassifier) gives what the fitted sklearn
    pipeline's predict_proba gives on the same inputs (detector outputs + pose summary), within 1e-6; two classes
    (sklearn's logistic of one decision value) and three (its softmax), on both kinds of inputs."""
    from gesture_learning import baselines, classifier, pose_summary
    from gesture_learning.evolution import bank
    det_path = os.path.join(DATA, 'detectors.yaml')
    with open(det_path) as f:
        det = yaml.safe_load(f)
    dataset = os.path.join(DATA, 'tiny_dataset')
    ds = read_dataset(dataset)
    ps = pose_summary.check_settings({'time_bins': 2, 'vertices': ['left_hand', 'right_hand'], 'spread': True})
    seqs = baselines.read_sequences(dataset, ds.files)
    F_ref = pose_summary.classifier_inputs(np.array([reference_detector_outputs(m, det) for m in ds.matrices]),
                                           pose_summary.summarise_all(seqs, ps))
    rng = np.random.default_rng(7)     # training inputs spread around the dataset's own
    F = F_ref[rng.integers(0, len(F_ref), 60)] + rng.normal(scale=0.3, size=(60, F_ref.shape[1]))
    y = np.arange(60) % len(names)
    F[:, 0] += y
    s = dict(bank.load_settings(None)['classifier'], kind='lda', lda_inputs=inputs_from)
    model, _ = classifier.train(F, y, names, s, seed=3, pose_summary_settings=ps)
    assert model['kind'] == 'lda' and model['inputs'] == (16 if inputs_from == 'pose_summary' else 19)
    sk = classifier.train.last_lda
    path = tmp_path / 'classifier.yaml'
    classifier.write(str(path), model)
    clf = classifier.read(str(path))
    X = F_ref[:, -clf['inputs']:]
    np.testing.assert_allclose(classifier.predict_proba(clf, F_ref), sk.predict_proba(X), atol=1e-12)
    out = subprocess.run([TOOL, dataset, det_path, str(path)], capture_output=True, text=True, check=True)
    lines = out.stdout.strip().splitlines()
    assert lines[0].split(',') == ['file', 'label', 'predicted'] + [f'p_{n}' for n in names]
    rows = [line.split(',') for line in lines[1:]]
    assert [r[0] for r in rows] == ds.files, out.stdout
    ref = sk.predict_proba(X)
    for row, p in zip(rows, ref, strict=True):
        np.testing.assert_allclose([float(v) for v in row[3:]], p, atol=1e-6)
        assert row[2] == names[int(np.argmax(p))]


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_evolve_detectors_set_kind_lda_writes_a_model_the_cpp_recogniser_reads(tmp_path):
    """evolve_detectors --set classifier.kind=lda: the files it writes are read by classify_dataset (C++), which
    gives the probabilities Python gives for the same matrices and sequences."""
    import sys
    from gesture_learning import baselines, classifier, pose_summary
    dataset = os.path.join(DATA, 'tiny_dataset')
    out = tmp_path / 'model'
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, 'src'), os.path.join(ROOT, '.pydeps'),
                                                       os.environ.get('PYTHONPATH', '')]))
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evolve_detectors'), '--data', dataset,
                        '--out', str(out), '--quiet', '--set', 'classifier.kind=lda', '--set', 'bank.detectors=3',
                        '--set', 'bank.generations=2', '--set', 'substrate.size=4'],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    clf = classifier.read(str(out / 'classifier.yaml'))
    assert clf['kind'] == 'lda' and clf['inputs'] == 3 + pose_summary.size(clf['pose_summary'])
    with open(out / 'detectors.yaml') as f:
        det = yaml.safe_load(f)
    ds = read_dataset(dataset)
    F = pose_summary.classifier_inputs(np.array([reference_detector_outputs(m, det) for m in ds.matrices]),
                                       pose_summary.summarise_all(baselines.read_sequences(dataset, ds.files),
                                                                  clf['pose_summary']))
    ref = classifier.predict_proba(clf, F)
    run = subprocess.run([TOOL, dataset, str(out / 'detectors.yaml'), str(out / 'classifier.yaml')],
                         capture_output=True, text=True, check=True)
    rows = [line.split(',') for line in run.stdout.strip().splitlines()[1:]]
    assert [r[0] for r in rows] == ds.files
    np.testing.assert_allclose([[float(v) for v in r[3:]] for r in rows], ref, atol=1e-6)


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_cpp_recogniser_refuses_labels_the_model_does_not_have(tmp_path):
    """A two-gesture model on a dataset with other gestures gave 'accuracy 0.2000' without a word: refused, naming
    the labels; --allow-other-labels runs it with a warning and counts them as wrong."""
    import shutil
    dataset = str(tmp_path / 'ds')
    shutil.copytree(os.path.join(DATA, 'tiny_dataset'), dataset)
    with open(os.path.join(dataset, 'labels.csv')) as f:
        text = f.read()
    with open(os.path.join(dataset, 'labels.csv'), 'w') as f:
        f.write(text.replace('hug_002.yaml,hug', 'hug_002.yaml,wave'))
    args = [TOOL, dataset, os.path.join(DATA, 'detectors.yaml'), os.path.join(DATA, 'classifier.yaml')]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 1
    assert 'labels.csv' in r.stderr and 'wave' in r.stderr and 'hit, hug' in r.stderr, r.stderr
    r = subprocess.run(args + ['--allow-other-labels'], capture_output=True, text=True)
    assert r.returncode == 0 and 'warning' in r.stderr and 'wave' in r.stderr, r.stderr
    rows = [line.split(',') for line in r.stdout.strip().splitlines()[1:]]
    assert len(rows) == 6 and rows[-1][1] == 'wave'


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
@pytest.mark.parametrize('names, frames, pose', [(['hit', 'hug'], 8, False), (['hit', 'hug', 'wave'], 20, False),
                                                 (['hit', 'hug', 'wave'], 12, True)])
def test_cpp_dtw_kernel_matches_python_and_sklearn(tmp_path, names, frames, pose):
    """Kind dtw_kernel: trained in Python on jittered copies of the dataset's sequences; classify_dataset (C++,
    makeClassifier reading classifier.yaml and prototypes.yaml) gives the probabilities Python gives for the
    dataset's own sequences, within 1e-6, and those are sklearn's predict_proba of the similarities; two classes
    and three, sequences resampled down (8 frames) and up (20), with the pose summary beside the similarities."""
    from gesture_learning import baselines, classifier
    from gesture_learning.evolution import bank
    dataset = os.path.join(DATA, 'tiny_dataset')
    ds = read_dataset(dataset)
    seqs = baselines.read_sequences(dataset, ds.files)
    rng = np.random.default_rng(11)
    y = np.arange(30) % len(names)
    train = []
    for c in y:
        s = seqs[int(rng.integers(0, len(seqs)))].copy()
        s[:, 19] += 0.3 * c                # each class moves the left hand elsewhere
        train.append((s + rng.normal(scale=0.02, size=s.shape)).astype(np.float32))
    st = bank.load_settings(None)
    s = dict(st['classifier'], kind='dtw_kernel', dtw_frames=frames, dtw_pose_summary=pose)
    model, _ = classifier.train(None, y, names, s, seed=3, sequences=train, pose_summary_settings=st['pose_summary'])
    assert ('pose_summary' in model) == pose
    path = tmp_path / 'classifier.yaml'
    classifier.write(str(path), model)
    clf = classifier.read(str(path))
    ref = classifier.predict_proba(clf, None, sequences=seqs)
    np.testing.assert_allclose(ref, classifier.train.last_logistic.predict_proba(
        classifier.DtwKernel.similarities(clf, seqs)), atol=1e-12)
    out = subprocess.run([TOOL, dataset, os.path.join(DATA, 'detectors.yaml'), str(path)], capture_output=True,
                         text=True, check=True)
    lines = out.stdout.strip().splitlines()
    assert lines[0].split(',') == ['file', 'label', 'predicted'] + [f'p_{n}' for n in names]
    rows = [line.split(',') for line in lines[1:]]
    assert [r[0] for r in rows] == ds.files, out.stdout
    for row, p in zip(rows, ref, strict=True):
        np.testing.assert_allclose([float(v) for v in row[3:]], p, atol=1e-6)
        assert row[2] == names[int(np.argmax(p))]


@pytest.mark.skipif(TOOL is None, reason='classify_dataset not built (make build)')
def test_cpp_dtw_kernel_fixture_matches_python():
    """The shipped test fixture (classifier_dtw_kernel.yaml + prototypes_dtw_kernel.yaml, also the nodelet
    rostest's): C++ and Python agree within 1e-6; a truncated prototypes file is refused by both, naming it."""
    from gesture_learning import baselines, classifier
    dataset = os.path.join(DATA, 'tiny_dataset')
    clf_path = os.path.join(DATA, 'classifier_dtw_kernel.yaml')
    clf = classifier.read(clf_path)
    ref = classifier.predict_proba(clf, None, sequences=baselines.load_sequences(dataset)[0])
    out = subprocess.run([TOOL, dataset, os.path.join(DATA, 'detectors.yaml'), clf_path], capture_output=True,
                         text=True, check=True)
    cpp = np.array([[float(v) for v in line.split(',')[3:]] for line in out.stdout.strip().splitlines()[1:]])
    np.testing.assert_allclose(cpp, ref, atol=1e-6)
    bad = os.path.join(DATA, 'classifier_dtw_kernel_truncated.yaml')
    run = subprocess.run([TOOL, dataset, os.path.join(DATA, 'detectors.yaml'), bad], capture_output=True, text=True)
    assert run.returncode == 1 and 'prototypes_truncated.yaml' in run.stderr and "'sequences'" in run.stderr, \
        run.stderr
    with pytest.raises(classifier.ModelError, match="prototypes_truncated.yaml: field 'sequences'"):
        classifier.read(bad)
