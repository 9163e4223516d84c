"""The pose summary: where the arms are during a gesture, as a few numbers the classifier sees beside the detectors.

Why: the affinity matrix says how every frame resembles every other, so it keeps how a pose changes over time but
not where the body is. Mirror images (point left / point right) and gestures that raise, hold and lower the arms
to different places (block / hug back) give nearly the same matrix. The pose summary adds that "where": for each
of `time_bins` equal stretches of the segment, the mean position of each listed vertex (subject frame, head
heights), and with `spread: true` also its standard deviation there: how far the vertex travels inside the
stretch, which tells a raise that arrives quickly and holds (stop sign) from a slower one to a higher place (raise
right), and a wave from a hand held still. With `time_bins: 0` the classifier sees the detectors only, as in the
thesis.

Computed from the encoded sequence (one row per frame, docs/RECOGNITION.md "Sequence files"), exactly as the C++
recogniser does (src/recognition/pose_summary.cpp); docs/MODEL_FORMATS.md (`classifier.yaml: pose_summary`) is the
contract.
"""
from typing import Dict, List, Sequence

import numpy as np

# The body vertex kinds in the order of the sequence encoding: kind k has columns 3k (present), 3k + 1 (x), 3k + 2 (y).
BODY_VERTICES = ('head', 'torso', 'left_shoulder', 'right_shoulder', 'left_elbow', 'right_elbow', 'left_hand',
                 'right_hand')
PRESENT_THRESHOLD = 0.5  # the encoding writes 1 for present, 0 for absent
# More bins than a gesture has frames only repeat frames (bin_bounds); a segment of 3 s at 30 Hz has 90. The cap
# keeps a typo (100 000 bins ran for ever) from sizing the summary, in settings and in model files alike.
MAX_TIME_BINS = 100


class PoseSummaryError(ValueError):
    """Bad pose-summary settings or a sequence it cannot summarise; the message names the field or the sequence."""


def check_settings(settings: Dict, where: str = 'pose_summary') -> Dict:
    """Returns {'time_bins': int, 'vertices': [names]} or raises PoseSummaryError naming the bad field."""
    if not isinstance(settings, dict):
        raise PoseSummaryError(f'{where}: expected a mapping, got {settings!r}')
    bins = settings.get('time_bins', 0)
    if not isinstance(bins, int) or isinstance(bins, bool) or not 0 <= bins <= MAX_TIME_BINS:
        raise PoseSummaryError(f"{where}.time_bins: must be an integer >= 0 and <= {MAX_TIME_BINS}, got {bins!r}")
    vertices = settings.get('vertices', [])
    if not isinstance(vertices, list) or not all(isinstance(v, str) for v in vertices):
        raise PoseSummaryError(f'{where}.vertices: expected a list of vertex names, got {vertices!r}')
    for v in vertices:
        if v not in BODY_VERTICES:
            raise PoseSummaryError(f"{where}.vertices: '{v}' is not one of {list(BODY_VERTICES)}")
    if len(set(vertices)) != len(vertices):
        raise PoseSummaryError(f'{where}.vertices: a vertex is listed twice: {vertices}')
    if bins > 0 and not vertices:
        raise PoseSummaryError(f'{where}.vertices: time_bins is {bins} but no vertex is listed')
    spread = settings.get('spread', False)  # absent in models written before it existed: means only
    if not isinstance(spread, bool):
        raise PoseSummaryError(f'{where}.spread: must be true or false, got {spread!r}')
    return {'time_bins': bins, 'vertices': list(vertices), 'spread': spread}


def size(settings: Dict) -> int:
    """Number of values: time_bins x vertices x 2, twice that with spread (0 when disabled)."""
    s = check_settings(settings)
    return s['time_bins'] * len(s['vertices']) * 2 * (2 if s['spread'] else 1)


def bin_bounds(n_frames: int, time_bins: int) -> List[tuple]:
    """Frame ranges [lo, hi) of the bins: lo = b * N // B, hi = max(lo + 1, (b + 1) * N // B), integers as in C++,
    so a segment shorter than B frames repeats frames rather than leaving a bin empty."""
    out = []
    for b in range(time_bins):
        lo = b * n_frames // time_bins
        out.append((lo, max(lo + 1, (b + 1) * n_frames // time_bins)))
    return out


def summarise(encoded: np.ndarray, settings: Dict, name: str = 'sequence') -> np.ndarray:
    """One encoded sequence (N x 34) -> the pose summary, float64: the means bin-major [bin 0: v0 x, v0 y, v1 x, ...],
    then, with spread, the population standard deviations in the same order. A vertex absent from every frame of a
    bin contributes (0, 0) to both, the torso centre at the gesture's start and no movement."""
    s = check_settings(settings)
    m = np.asarray(encoded, dtype=np.float32)
    if m.ndim != 2 or m.shape[0] == 0 or m.shape[1] < 3 * len(BODY_VERTICES):
        raise PoseSummaryError(f'{name}: expected a non-empty encoded sequence (frames x 34), got shape {m.shape}')
    means, spreads = [], []
    for lo, hi in bin_bounds(m.shape[0], s['time_bins']):
        rows = m[lo:hi].astype(np.float64)
        for v in s['vertices']:
            k = BODY_VERTICES.index(v)
            present = rows[:, 3 * k] > PRESENT_THRESHOLD
            if present.any():
                xy = rows[present][:, [3 * k + 1, 3 * k + 2]]
                means += [float(xy[:, 0].mean()), float(xy[:, 1].mean())]
                spreads += [float(xy[:, 0].std()), float(xy[:, 1].std())]
            else:
                means += [0.0, 0.0]
                spreads += [0.0, 0.0]
    return np.asarray(means + (spreads if s['spread'] else []), dtype=np.float64)


def summarise_all(sequences: Sequence[np.ndarray], settings: Dict, names: Sequence[str] = None) -> np.ndarray:
    """Many encoded sequences -> (n, size(settings))."""
    names = list(names) if names is not None else [f'sequence {i}' for i in range(len(sequences))]
    out = np.zeros((len(sequences), size(settings)), dtype=np.float64)
    for i, (n, m) in enumerate(zip(names, sequences)):
        out[i] = summarise(m, settings, n)
    return out


def classifier_inputs(detector_outputs: np.ndarray, summaries: np.ndarray = None) -> np.ndarray:
    """What the classifier takes: the detector outputs, then the pose summary (when there is one)."""
    F = np.asarray(detector_outputs, dtype=np.float64)
    if summaries is None or np.asarray(summaries).shape[-1] == 0:
        return F
    P = np.asarray(summaries, dtype=np.float64)
    if len(P) != len(F):
        raise PoseSummaryError(f'{len(F)} detector output rows but {len(P)} pose summaries')
    return np.hstack([F, P])
