#!/usr/bin/python3
"""Draws docs/images/affinity_matrices.png: affinity matrices of a dataset folder written by the recognition
dataset writer (raw N x N and the detectors' S x S input after INTER_AREA + minmax), one column per file.

  draw_affinity_matrices.py <dataset_dir> <file> [<file> ...] [--size 10] [--out docs/images/affinity_matrices.png]
"""
import argparse
import os
import sys

import cv2
import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src'))
from gesture_learning.datasets import read_matrix  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'docs', 'images', 'affinity_matrices.png')


def preprocess(m, s):
    """docs/MODEL_FORMATS.md preprocessing: INTER_AREA resize, then minmax (range <= 1e-6 -> zeros)."""
    m = np.asarray(m, dtype=np.float32)
    if m.shape[0] != s:
        m = cv2.resize(m, (s, s), interpolation=cv2.INTER_AREA)
    lo, hi = float(m.min()), float(m.max())
    return np.zeros_like(m) if not hi - lo > 1e-6 else (m - np.float32(lo)) / np.float32(hi - lo)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('dataset')
    ap.add_argument('files', nargs='+')
    ap.add_argument('--size', type=int, default=10)
    ap.add_argument('--out', default=OUT)
    a = ap.parse_args()
    fig, axes = plt.subplots(2, len(a.files), figsize=(2.3 * len(a.files), 4.6), squeeze=False)
    for c, f in enumerate(a.files):
        m = read_matrix(os.path.join(a.dataset, f))
        axes[0][c].imshow(m, cmap='magma', vmin=0, vmax=1)
        axes[0][c].set_title(f'{os.path.splitext(f)[0]}\n{m.shape[0]} x {m.shape[0]} frames', fontsize=9)
        axes[1][c].imshow(preprocess(m, a.size), cmap='magma', vmin=0, vmax=1)
        axes[1][c].set_title(f'detector input {a.size} x {a.size}', fontsize=9)
        for r in range(2):
            axes[r][c].set_xticks([])
            axes[r][c].set_yticks([])
    fig.suptitle('Affinity matrices (similarity of every frame pair; black = rejected by the threshold)', fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fig.savefig(a.out, dpi=90)
    print(f'wrote {a.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
