"""Baselines on the same data as the evolved recogniser: DTW with 1-nearest-neighbour over feature-graph sequences
(the standard method of the Gesture Recognition Toolkit). numpy only; mirrors src/recognition/sequences.cpp.

A dataset folder written by the extraction tool holds, beside the affinity matrices and ``labels.csv``, one
sequence file per gesture: ``sequences/<stem>.yaml`` for the matrix file ``<stem>.yaml`` (format in
docs/RECOGNITION.md, "Sequence files"): OpenCV FileStorage YAML with ``format: gesture_learning/sequence``,
``version: 1``, ``label``, ``columns`` and node ``mat`` (one row per frame, 34 float32 columns).

DTW (same definition as the C++ ``dtwDistance``): per-frame cost = Euclidean distance between rows; Sakoe-Chiba
band ``|i - j| <= max(ceil(band_fraction * max(n, m)), |n - m|)``; distance = accumulated cost / (n + m);
1-NN ties go to the earlier training sequence.
"""
import dataclasses
import math
import os
from typing import List, Sequence, Tuple

import cv2
import numpy as np

from gesture_learning.datasets import DatasetError, check_nesting, read_dataset

SEQUENCE_FORMAT = 'gesture_learning/sequence'
SEQUENCE_COLUMNS = 34
# = the C++ declaration of dtw/band_fraction (GRT's default warping radius); test_settings_defaults checks it
DEFAULT_BAND_FRACTION = 0.2


@dataclasses.dataclass
class SequenceSet:
    """The sequences of a dataset folder, in labels.csv order."""
    files: List[str]
    labels: List[str]
    splits: List[str]
    sequences: List[np.ndarray]


def read_sequence(path: str) -> Tuple[np.ndarray, str]:
    """Reads one sequence file; returns (N x 34 float32 array, label). Raises DatasetError naming file and field."""
    if not os.path.isfile(path):
        raise DatasetError(f'{path}: cannot open (missing)')
    # Read here and parsed from memory, so that the nesting is checked before OpenCV's recursive parser sees it
    try:
        with open(path, 'rb') as f:
            text = f.read().decode('utf-8')
    except OSError as e:
        raise DatasetError(f'{path}: cannot open (unreadable): {e.strerror}') from None
    except UnicodeDecodeError as e:
        raise DatasetError(f'{path}: not a text file (not UTF-8 at byte {e.start})') from None
    check_nesting(text, path)
    try:
        fs = cv2.FileStorage(text, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY | cv2.FILE_STORAGE_FORMAT_YAML)
    except (cv2.error, SystemError) as e:
        raise DatasetError(f'{path}: FileStorage could not parse it: {getattr(e, "err", e)}') from None
    try:
        fmt = fs.getNode('format').string()
        if fmt != SEQUENCE_FORMAT:
            raise DatasetError(f"{path}: field 'format': expected '{SEQUENCE_FORMAT}', got '{fmt}'")
        version = fs.getNode('version')
        if version.isNone() or version.real() != 1:
            raise DatasetError(f"{path}: field 'version': this reader knows version 1")
        label = fs.getNode('label').string()
        mat = fs.getNode('mat').mat()
    except cv2.error as e:   # e.g. a 'mat' that is not an opencv-matrix
        raise DatasetError(f"{path}: FileStorage error: {e.err}") from None
    finally:
        fs.release()
    if mat is None or mat.size == 0:
        raise DatasetError(f"{path}: field 'mat': missing or empty")
    mat = np.asarray(mat, dtype=np.float32)
    if mat.ndim == 1:
        mat = mat.reshape(1, -1)
    if mat.shape[1] != SEQUENCE_COLUMNS:
        raise DatasetError(f"{path}: field 'mat': {mat.shape[1]} columns, expected {SEQUENCE_COLUMNS}")
    if not np.all(np.isfinite(mat)):
        raise DatasetError(f"{path}: field 'mat': holds NaN or infinite values")
    return mat, label


def sequence_path(dataset_dir: str, matrix_file: str) -> str:
    """Where the sequence of a matrix file lives: sequences/<stem>.yaml for <stem>.yaml."""
    return os.path.join(dataset_dir, 'sequences', os.path.splitext(os.path.basename(matrix_file))[0] + '.yaml')


def read_sequences(dataset_dir: str, files: Sequence[str]) -> List[np.ndarray]:
    """The sequences of `files` (matrix files of the folder), in that order. Raises DatasetError naming a bad file."""
    return [read_sequence(sequence_path(dataset_dir, f))[0] for f in files]


def load_sequence_set(dataset_dir: str) -> SequenceSet:
    """Reads labels.csv of a dataset folder and sequences/<stem>.yaml for every entry."""
    ds = read_dataset(dataset_dir)
    return SequenceSet(list(ds.files), list(ds.labels), list(ds.splits), read_sequences(dataset_dir, ds.files))


def load_sequences(dataset_dir: str) -> Tuple[List[np.ndarray], List[str]]:
    """(sequences, labels) of a dataset folder, in labels.csv order (see load_sequence_set for files and splits)."""
    s = load_sequence_set(dataset_dir)
    return s.sequences, s.labels


_DTW_BATCH_CELLS = 4_000_000  # cells (pairs x n x M) per batch of dtw_distances: its two arrays stay near 32 MB each


def _frames(x) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or x.shape[0] == 0:
        raise ValueError(f'dtw: sequences must be non-empty 2-D arrays (frames x columns), got shape {x.shape}')
    return x


def dtw_distances(a: np.ndarray, others: Sequence[np.ndarray],
                  band_fraction: float = DEFAULT_BAND_FRACTION) -> np.ndarray:
    """DTW distance (as the C++ dtwDistance) of sequence `a` to each of `others` (rows = frames), all pairs in one
    pass: the others are padded to the longest, and the recurrence runs over the anti-diagonals of every pair at
    once, so a 1-NN query costs n + M numpy steps instead of that per pair. Every cell is computed with the same
    operations as one pair alone, so the distances are bit-identical to one pair at a time."""
    a = _frames(a)
    bs = [_frames(b) for b in others]
    n = a.shape[0]
    for b in bs:
        if b.shape[1] != a.shape[1]:
            raise ValueError(f'dtw: sequences of different widths ({a.shape[1]} vs {b.shape[1]} columns)')
    if not bs:
        return np.zeros(0)
    # Two (pairs x n x M) float64 arrays, batched so that thousands of long sequences do not take gigabytes at
    # once (one pair longer than the bound still goes alone; its n x m x columns difference is made one pair at a time).
    per_pair = n * max(b.shape[0] for b in bs)
    chunk = max(1, _DTW_BATCH_CELLS // per_pair)
    if len(bs) > chunk:
        return np.concatenate([dtw_distances(a, bs[s:s + chunk], band_fraction) for s in range(0, len(bs), chunk)])
    lengths = np.array([b.shape[0] for b in bs])
    M = int(lengths.max())
    cost = np.full((len(bs), n, M), np.inf)
    i_idx, j_idx = np.indices((n, M))
    for q, b in enumerate(bs):
        m = b.shape[0]
        band = max(int(math.ceil(band_fraction * max(n, m))), abs(n - m))
        c = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))
        c[np.abs(i_idx[:, :m] - j_idx[:, :m]) > band] = np.inf
        cost[q, :, :m] = c            # columns beyond m stay infinite: no path of this pair reaches them
    # Accumulated cost, padded: acc[q, i + 1, j + 1] = D_q[i][j]. Filled one anti-diagonal at a time.
    acc = np.full((len(bs), n + 1, M + 1), np.inf)
    acc[:, 0, 0] = 0.0
    for k in range(n + M - 1):
        i = np.arange(max(0, k - M + 1), min(n - 1, k) + 1)
        j = k - i
        acc[:, i + 1, j + 1] = cost[:, i, j] + np.minimum(np.minimum(acc[:, i, j], acc[:, i, j + 1]),
                                                          acc[:, i + 1, j])
    return acc[np.arange(len(bs)), n, lengths] / (n + lengths)


def dtw_distance(a: np.ndarray, b: np.ndarray, band_fraction: float = DEFAULT_BAND_FRACTION) -> float:
    """DTW distance of two sequences (rows = frames), as the C++ dtwDistance."""
    return float(dtw_distances(a, [b], band_fraction)[0])


def dtw_1nn_predict(train_seqs: Sequence[np.ndarray], train_labels: Sequence[str], test_seqs: Sequence[np.ndarray],
                    band_fraction: float = DEFAULT_BAND_FRACTION) -> List[str]:
    """The label of each test sequence's nearest training sequence under dtw_distance."""
    if len(train_seqs) == 0 or len(train_seqs) != len(train_labels):
        raise ValueError('dtw 1-NN: need as many training labels as training sequences, and at least one')
    out = []
    for t in test_seqs:
        d = dtw_distances(t, train_seqs, band_fraction)
        out.append(train_labels[int(np.argmin(d))])  # argmin: first of equal minima, as the C++ side
    return out


def dtw_distance_matrix(seqs: Sequence[np.ndarray], band_fraction: float = DEFAULT_BAND_FRACTION) -> np.ndarray:
    """(n, n) DTW distances of all pairs, each pair computed once (the distance is symmetric); 0 on the diagonal."""
    n = len(seqs)
    d = np.zeros((n, n))
    for i in range(n - 1):
        d[i, i + 1:] = d[i + 1:, i] = dtw_distances(seqs[i], seqs[i + 1:], band_fraction)
    return d


def dtw_1nn_leave_one_out(seqs: Sequence[np.ndarray], labels: Sequence[str],
                          band_fraction: float = DEFAULT_BAND_FRACTION) -> List[str]:
    """Leave-one-out predictions of DTW 1-NN (it has no training, so each pair is computed once)."""
    n = len(seqs)
    if n < 2 or n != len(labels):
        raise ValueError('dtw leave-one-out: need at least two sequences and one label each')
    d = dtw_distance_matrix(seqs, band_fraction)
    np.fill_diagonal(d, np.inf)
    return [labels[int(np.argmin(d[i]))] for i in range(n)]
