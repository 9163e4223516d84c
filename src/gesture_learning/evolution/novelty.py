"""Novelty search (Lehman & Stanley 2011): novelty = mean distance to the k nearest neighbours in behaviour
space, over the current population plus an archive of past novel behaviours whose entry threshold adapts.

A detector's behaviour descriptor is its vector of outputs on (a fixed, seeded subset of) the training matrices;
distance is the root-mean-square difference of two descriptors, so thresholds do not depend on the subset size.
The original had neither nearest neighbours nor an archive (original_code_notes.md §3).
"""
from typing import Dict, List

import numpy as np


def rms_distances(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """(len(A), len(B)) root-mean-square distances between descriptor rows."""
    A = np.asarray(A, dtype=np.float64)
    B = np.asarray(B, dtype=np.float64)
    d2 = (A * A).sum(1)[:, None] + (B * B).sum(1)[None, :] - 2.0 * (A @ B.T)
    return np.sqrt(np.maximum(d2, 0.0) / A.shape[1])


def novelty_scores(population: np.ndarray, archive: np.ndarray, k: int) -> np.ndarray:
    """Mean distance of each population descriptor to its k nearest neighbours among the *other* members of the
    population and the whole archive (a genome is never its own neighbour; an identical twin is, at distance 0)."""
    P = np.asarray(population, dtype=np.float64)
    refs = P if archive is None or len(archive) == 0 else np.vstack([P, archive])
    D = rms_distances(P, refs)
    D[np.arange(len(P)), np.arange(len(P))] = np.inf
    kk = max(1, min(k, refs.shape[0] - 1))
    if kk < 1 or refs.shape[0] < 2:
        return np.zeros(len(P))
    nearest = np.partition(D, kk - 1, axis=1)[:, :kk]
    return nearest.mean(axis=1)


class NoveltyArchive:
    """Archive of novel descriptors with Lehman & Stanley's dynamic threshold rho_min.

    After each generation: every genome with novelty > threshold enters the archive (in population order); if
    more than `raise_above` entered in this generation the threshold is multiplied by `raise_factor` (too easy);
    if none entered for `lower_after` generations in a row it is multiplied by `lower_factor` (too hard).
    The oldest entries leave once `max_size` is reached, which bounds time and memory of long runs."""

    def __init__(self, threshold: float, lower_after: int, lower_factor: float, raise_above: int,
                 raise_factor: float, max_size: int):
        # every argument required: the settings (bank.EVOLUTION novelty.*) are their one declaration
        if threshold <= 0:
            raise ValueError(f'novelty.archive_threshold must be > 0, got {threshold}')
        if lower_after < 1 or raise_above < 0 or not 0 < lower_factor < 1 or raise_factor <= 1 or max_size < 1:
            raise ValueError('novelty archive: need lower_after >= 1, raise_above >= 0, 0 < lower_factor < 1, '
                             'raise_factor > 1, max_size >= 1')
        self.threshold = float(threshold)
        self.lower_after = int(lower_after)
        self.lower_factor = float(lower_factor)
        self.raise_above = int(raise_above)
        self.raise_factor = float(raise_factor)
        self.max_size = int(max_size)
        self.entries: List[List[float]] = []
        self.generations_without_addition = 0
        self.added_last = 0

    def array(self, width: int) -> np.ndarray:
        return np.array(self.entries, dtype=np.float64) if self.entries else np.empty((0, width))

    def update(self, descriptors: np.ndarray, novelty: np.ndarray) -> int:
        """Adds the novel descriptors of one generation, adapts the threshold; returns how many entered."""
        added = 0
        for d, n in zip(descriptors, novelty):
            if n > self.threshold:
                self.entries.append([float(v) for v in d])
                added += 1
        if len(self.entries) > self.max_size:
            del self.entries[:len(self.entries) - self.max_size]
        if added > self.raise_above:
            self.threshold *= self.raise_factor
        if added == 0:
            self.generations_without_addition += 1
            if self.generations_without_addition >= self.lower_after:
                self.threshold *= self.lower_factor
                self.generations_without_addition = 0
        else:
            self.generations_without_addition = 0
        self.added_last = added
        return added

    def state(self) -> Dict:
        return {'threshold': self.threshold, 'entries': self.entries,
                'generations_without_addition': self.generations_without_addition, 'added_last': self.added_last}

    def restore(self, state: Dict) -> None:
        self.threshold = float(state['threshold'])
        self.entries = [list(map(float, e)) for e in state['entries']]
        self.generations_without_addition = int(state['generations_without_addition'])
        self.added_last = int(state['added_last'])


def fisher_separation(outputs: np.ndarray, positive: np.ndarray) -> np.ndarray:
    """Objective: how well each detector's output separates the positive classes from the rest, as the Fisher
    ratio F = (m1 - m0)^2 / (v1 + v0) mapped to [0, 1) by F / (1 + F). outputs: (n_examples, n_detectors)."""
    Y = np.asarray(outputs, dtype=np.float64)
    pos = np.asarray(positive, dtype=bool)
    a, b = Y[pos], Y[~pos]
    if len(a) == 0 or len(b) == 0:
        return np.zeros(Y.shape[1])
    f = (a.mean(0) - b.mean(0)) ** 2 / (a.var(0) + b.var(0) + 1e-6)
    return f / (1.0 + f)
