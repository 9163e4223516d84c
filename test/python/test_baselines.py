"""The DTW 1-NN baseline in Python: hand-computed distances, and agreement with the C++ side on a dataset written
by the C++ dataset writer (test/data/recognition/tiny_dataset, made by
`synthetic_dataset test/data/recognition/tiny_dataset --gestures hit,hug --trials 3 --frames 12 --noise 0.1 --seed 2`)."""
import itertools
import os
import shutil
import subprocess

import numpy as np
import pytest

from gesture_learning import baselines
from gesture_learning.datasets import DatasetError
from package_tools import built_tool

TINY = os.path.join(os.path.dirname(__file__), '..', 'data', 'recognition', 'tiny_dataset')


def test_dtw_hand_computed():
    a = np.array([[0.0], [1.0], [2.0]])
    b = np.array([[0.0], [2.0]])
    assert baselines.dtw_distance(a, b, 1.0) == pytest.approx(0.2, abs=1e-15)
    assert baselines.dtw_distance(b, a, 1.0) == pytest.approx(0.2, abs=1e-15)
    assert baselines.dtw_distance(a, a) == 0.0
    f = np.array([[9.0], [0], [0], [0], [0], [0], [0], [0]])
    g = np.array([[9.0], [9], [9], [9], [9], [0], [0], [0]])
    assert baselines.dtw_distance(f, g, 1.0) == 0.0
    assert baselines.dtw_distance(f, g, 0.1) == pytest.approx(27.0 / 16.0)  # band 1
    with pytest.raises(ValueError):
        baselines.dtw_distance(a, np.zeros((2, 2)))
    with pytest.raises(ValueError):
        baselines.dtw_distance(np.zeros((0, 1)), a)


def _dtw_textbook(a, b, band_fraction):
    """The definition, one cell at a time (the reference the batched version must equal)."""
    import math
    n, m = len(a), len(b)
    band = max(int(math.ceil(band_fraction * max(n, m))), abs(n - m))
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(n):
        for j in range(m):
            if abs(i - j) <= band:
                c = np.sqrt(((a[i] - b[j]) ** 2).sum())
                acc[i + 1, j + 1] = c + min(min(acc[i, j], acc[i, j + 1]), acc[i + 1, j])
    return acc[n, m] / (n + m)


def test_dtw_batched_equals_one_pair_at_a_time(monkeypatch):
    rng = np.random.default_rng(5)
    seqs = [rng.random((int(rng.integers(1, 25)), 3)) for _ in range(12)]
    for band in (0.1, 0.2, 1.0):
        for a in seqs[:4]:
            got = baselines.dtw_distances(a, seqs, band)
            assert got.tolist() == [_dtw_textbook(a, b, band) for b in seqs]     # bit for bit
    assert baselines.dtw_distances(seqs[0], []).shape == (0,)
    monkeypatch.setattr(baselines, '_DTW_BATCH_CELLS', 1)     # one pair per batch: the same distances
    assert baselines.dtw_distances(seqs[0], seqs, 0.2).tolist() == [_dtw_textbook(seqs[0], b, 0.2) for b in seqs]
    with pytest.raises(ValueError, match='widths'):
        baselines.dtw_distances(seqs[0], [seqs[1], np.zeros((3, 2))])


def cpp_dtw_baseline(folder, *args):
    """({(file, file): distance}, {file: leave-one-out prediction}) as the C++ dtw_baseline prints them."""
    out = subprocess.run([built_tool('dtw_baseline'), str(folder), '--distances', *args], capture_output=True,
                         text=True, check=True).stdout
    distances, predicted = {}, {}
    for line in out.splitlines():
        f = line.split('\t')
        if f[0] == 'distance':
            distances[f[1], f[2]] = float(f[3])          # printed with %.17g: the double itself
        elif len(f) == 3:
            predicted[f[0]] = f[2]                        # file, label, predicted
    return distances, predicted


def test_reads_the_cpp_dataset_and_agrees_with_cpp_dtw(tmp_path):
    seqs, labels = baselines.load_sequences(TINY)
    assert labels == ['hit'] * 3 + ['hug'] * 3
    assert all(s.shape[1] == baselines.SEQUENCE_COLUMNS and s.dtype == np.float32 for s in seqs)
    files = baselines.load_sequence_set(TINY).files
    assert files[0] == 'hit_000.yaml'
    # every pairwise distance against the C++ dtwDistance on the same files, at the default band and a wider one
    for band, args in ((baselines.DEFAULT_BAND_FRACTION, ()), (0.5, ('--band', '0.5'))):
        cpp, _ = cpp_dtw_baseline(TINY, *args)
        assert set(cpp) == set(itertools.product(files, files)), sorted(cpp)
        for (i, a), (k, b) in itertools.product(enumerate(files), repeat=2):
            assert baselines.dtw_distance(seqs[i], seqs[k], band) == pytest.approx(cpp[a, b], rel=1e-12, abs=1e-15), \
                (a, b, band)
    # leave-one-out 1-NN: all six right, as the C++ tool says
    predicted = [baselines.dtw_1nn_predict(seqs[:i] + seqs[i + 1:], labels[:i] + labels[i + 1:], [seqs[i]])[0]
                 for i in range(len(seqs))]
    assert predicted == labels
    assert baselines.dtw_1nn_leave_one_out(seqs, labels) == predicted
    assert [cpp_dtw_baseline(TINY)[1][f] for f in files] == predicted
    # with two labels swapped 1-NN is wrong for some examples: the same ones, with the same answers, on both sides
    relabelled = tmp_path / 'relabelled'
    shutil.copytree(TINY, relabelled)
    wrong = {'hit_000.yaml': 'hug', 'hug_001.yaml': 'hit'}
    swapped = [wrong.get(f, label) for f, label in zip(files, labels)]
    (relabelled / 'labels.csv').write_text('file,label\n' + ''.join(f'{f},{l}\n' for f, l in zip(files, swapped)))
    python = baselines.dtw_1nn_leave_one_out(*baselines.load_sequences(str(relabelled)))
    assert python != swapped
    assert [cpp_dtw_baseline(relabelled)[1][f] for f in files] == python


def test_nearest_neighbour_can_be_wrong():
    train = [np.zeros((5, 2)), np.ones((5, 2))]
    assert baselines.dtw_1nn_predict(train, ['zero', 'one'], [np.full((4, 2), 0.9), np.full((6, 2), 0.1)]) == \
        ['one', 'zero']
    with pytest.raises(ValueError):
        baselines.dtw_1nn_predict([], [], [np.zeros((1, 2))])


def test_bad_sequence_files(tmp_path):
    with pytest.raises(DatasetError, match='missing'):
        baselines.read_sequence(str(tmp_path / 'nope.yaml'))
    p = tmp_path / 'other.yaml'
    p.write_text('%YAML:1.0\n---\nformat: "something/else"\n')
    with pytest.raises(DatasetError, match="field 'format'"):
        baselines.read_sequence(str(p))
