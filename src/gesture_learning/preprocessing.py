"""The one preprocessing of affinity matrices, used identically in training and in use.

docs/MODEL_FORMATS.md (`detectors.yaml: preprocessing`) is the contract; the C++ recognition core implements the
same two steps. The original normalised in training and not in use (original_code_notes.md §9): every Python
caller goes through :func:`preprocess` so that cannot happen again.
"""
from typing import Dict, Iterable, List, Sequence

import cv2
import numpy as np

RESIZE_METHODS = ('inter_area', 'none')
NORMALISATIONS = ('minmax', 'none')


class PreprocessingError(ValueError):
    """Bad preprocessing settings or a matrix that cannot be preprocessed; the message names what."""


def check_settings(settings: Dict) -> Dict:
    """Returns {'resize': ..., 'normalisation': ...} or raises PreprocessingError naming the bad field."""
    if not isinstance(settings, dict):
        raise PreprocessingError(f'preprocessing: expected a mapping, got {settings!r}')
    resize = settings.get('resize', 'inter_area')
    norm = settings.get('normalisation', 'minmax')
    if resize not in RESIZE_METHODS:
        raise PreprocessingError(f"preprocessing.resize: '{resize}' is not one of {RESIZE_METHODS}")
    if norm not in NORMALISATIONS:
        raise PreprocessingError(f"preprocessing.normalisation: '{norm}' is not one of {NORMALISATIONS}")
    return {'resize': resize, 'normalisation': norm}


MINMAX_EPSILON = 1e-6  # as the C++ kMinMaxEpsilon: a smaller range is rounding noise, the matrix counts as constant


def preprocess(matrix: np.ndarray, size: int, settings: Dict, name: str = 'matrix') -> np.ndarray:
    """One square matrix -> S x S: resize (cv2.INTER_AREA, skipped when already S x S), then per-matrix min-max
    normalisation to [0, 1] (a range <= 1e-6 counts as constant: all zeros). Computed in float32 step by step as
    the C++ recogniser does (src/recognition/affinity.cpp preprocess), returned as float64."""
    s = check_settings(settings)
    m = np.asarray(matrix)
    if m.ndim != 2 or m.size == 0:
        raise PreprocessingError(f'{name}: expected a non-empty 2-D matrix, got shape {m.shape}')
    if m.shape[0] != m.shape[1]:
        raise PreprocessingError(f'{name}: affinity matrices are square, got {m.shape[0]}x{m.shape[1]}')
    m = m.astype(np.float32)
    if not np.all(np.isfinite(m)):
        raise PreprocessingError(f'{name}: holds NaN or infinite values')
    if m.shape[0] != size:
        if s['resize'] == 'none':
            raise PreprocessingError(f'{name}: is {m.shape[0]}x{m.shape[1]} but the substrate is {size}x{size} and '
                                     f"preprocessing.resize is 'none' (use 'inter_area')")
        # INTER_AREA averages pixel areas: the right filter for shrinking an N x N affinity matrix (thesis §5.1).
        m = cv2.resize(m, (size, size), interpolation=cv2.INTER_AREA)
    else:
        m = m.copy()
    if s['normalisation'] == 'minmax':
        lo, hi = np.float32(m.min()), np.float32(m.max())
        rng = np.float32(hi - lo)
        m = (m - lo) / rng if rng > MINMAX_EPSILON else np.zeros_like(m)
    return m.astype(np.float64)


def preprocess_all(matrices: Sequence[np.ndarray], size: int, settings: Dict,
                   names: Iterable[str] = None) -> np.ndarray:
    """Many matrices -> (n, S*S) float64, rows flattened row-major (index = row * S + col)."""
    names = list(names) if names is not None else [f'matrix {i}' for i in range(len(matrices))]
    check_settings(settings)
    if check_settings(settings)['resize'] == 'none':
        shapes = {}
        for n, m in zip(names, matrices):
            shapes.setdefault(tuple(np.shape(m)), n)
        if len(shapes) > 1:
            desc = ', '.join(f'{a}x{b} (e.g. {n})' for (a, b), n in sorted(shapes.items()))
            raise PreprocessingError(f"matrices of mixed sizes: {desc}; preprocessing.resize is 'none' "
                                     f"(use 'inter_area' to bring them to one size)")
    out = np.empty((len(matrices), size * size), dtype=np.float64)
    for i, (n, m) in enumerate(zip(names, matrices)):
        out[i] = preprocess(m, size, settings, n).reshape(-1)
    return out


def stack_raw(matrices: Sequence[np.ndarray], names: List[str]) -> np.ndarray:
    """Raw matrices flattened into (n, rows*cols), for baselines; raises PreprocessingError on mixed sizes."""
    shapes = {tuple(np.shape(m)) for m in matrices}
    if len(shapes) != 1:
        raise PreprocessingError(f'raw matrices of mixed sizes {sorted(shapes)}')
    return np.stack([np.asarray(m, dtype=np.float64).reshape(-1) for m in matrices])
