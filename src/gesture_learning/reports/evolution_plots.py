"""Pictures of detector evolution and classifier training, like the thesis' figures (small PNGs, Agg backend)."""
import os
from typing import Dict, List, Optional, Sequence

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=80, bbox_inches='tight')
    plt.close(fig)


def fitness_over_generations(detectors: Sequence[Dict], path: str, title: str = '') -> None:
    """Objective (class separation) and combined fitness per generation: mean and best of the population, for
    every detector (thin lines) and their median (thick)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, key, name in ((axes[0], 'objective', 'objective (Fisher separation)'),
                          (axes[1], 'fitness', 'fitness (novelty/objective mix)')):
        best = np.array([[h[f'{key}_max'] for h in d['history']] for d in detectors])
        mean = np.array([[h[f'{key}_mean'] for h in d['history']] for d in detectors])
        gens = np.arange(best.shape[1])
        for row in best:
            ax.plot(gens, row, color='tab:red', alpha=0.08, lw=0.8)
        for row in mean:
            ax.plot(gens, row, color='tab:blue', alpha=0.08, lw=0.8)
        ax.plot(gens, np.median(best, 0), color='tab:red', lw=2, label='best (median over detectors)')
        ax.plot(gens, np.median(mean, 0), color='tab:blue', lw=2, label='mean (median over detectors)')
        ax.set_xlabel('generation')
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc='lower right')
    fig.suptitle(title or f'{len(detectors)} detector evolutions')
    _save(fig, path)


def cppn_growth(detectors: Sequence[Dict], path: str) -> None:
    fig, ax = plt.subplots(figsize=(5, 3.2))
    nodes = np.array([[h['cppn_nodes_mean'] for h in d['history']] for d in detectors])
    conns = np.array([[h['cppn_connections_mean'] for h in d['history']] for d in detectors])
    ax.plot(np.median(nodes, 0), label='nodes (population mean, median over detectors)')
    ax.plot(np.median(conns, 0), label='enabled connections')
    ax.set_xlabel('generation')
    ax.set_ylabel('CPPN size')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, path)


def detector_heatmaps(W: np.ndarray, size: int, path: str, max_shown: int = 50,
                      titles: Optional[List[str]] = None) -> None:
    """Each detector's weights on the S x S substrate grid (red positive, blue negative)."""
    n = min(len(W), max_shown)
    cols = min(10, n)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(cols * 1.1, rows * 1.2), squeeze=False)
    lim = float(np.abs(W[:n]).max()) or 1.0
    for i, ax in enumerate(axes.flat):
        ax.axis('off')
        if i < n:
            ax.imshow(W[i].reshape(size, size), cmap='RdBu_r', vmin=-lim, vmax=lim, interpolation='nearest')
            ax.set_title(titles[i] if titles else str(i), fontsize=6)
    fig.suptitle(f'detector weights on the {size}x{size} substrate (+/-{lim:.2g})', fontsize=9)
    _save(fig, path)


def training_curve(curve: Dict, path: str, title: str = '') -> None:
    """Training accuracy of the RPROP classifier over iterations (test accuracy only shown, never used)."""
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(curve['iteration'], curve['train_accuracy'], label='training accuracy')
    if curve.get('validation_accuracy'):
        ax.plot(curve['validation_iteration'], curve['validation_accuracy'], ':',
                label='validation accuracy (CV inside training data)')
        ax.axvline(curve['chosen_iterations'], color='grey', lw=0.8)
    if curve.get('test_accuracy'):
        ax.plot(curve['iteration'], curve['test_accuracy'], '--', label='test accuracy (shown only)')
    ax.set_xlabel('RPROP iteration')
    ax.set_ylabel('accuracy')
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc='lower right')
    ax.set_title(title or 'classifier training', fontsize=9)
    _save(fig, path)


def confusion(cm: np.ndarray, class_names: Sequence[str], path: str, title: str = '') -> None:
    cm = np.asarray(cm)
    k = len(class_names)
    fig, ax = plt.subplots(figsize=(1.0 + 0.45 * k, 0.8 + 0.45 * k))
    rates = cm / np.maximum(cm.sum(1, keepdims=True), 1)
    ax.imshow(rates, cmap='Blues', vmin=0, vmax=1)
    for i in range(k):
        for j in range(k):
            if cm[i, j]:
                ax.text(j, i, str(int(cm[i, j])), ha='center', va='center', fontsize=7,
                        color='white' if rates[i, j] > 0.5 else 'black')
    ax.set_xticks(range(k))
    ax.set_yticks(range(k))
    ax.set_xticklabels(class_names, rotation=90, fontsize=7)
    ax.set_yticklabels(class_names, fontsize=7)
    ax.set_xlabel('predicted')
    ax.set_ylabel('true')
    ax.set_title(title or 'confusion matrix', fontsize=9)
    _save(fig, path)
