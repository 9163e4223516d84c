"""Figures of the learning experiments (matplotlib, Agg): the thesis' Figs. 27-28 and learning curves."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path):
    fig.savefig(path, dpi=72)
    plt.close(fig)


def confidence_traces(panels, title, path):
    """panels: list of (column title, row title, trace (N+1, K, R), mapping (K,)) laid out as a grid of
    rows (accuracies) x columns (noise models). Right mappings' confidences in green, wrong ones in red, as in
    the thesis' Figs. 27-28."""
    cols = sorted({p[0] for p in panels}, key=[p[0] for p in panels].index)
    rows = sorted({p[1] for p in panels}, key=[p[1] for p in panels].index)
    fig, axes = plt.subplots(len(rows), len(cols), figsize=(4.2 * len(cols), 1.7 * len(rows)), squeeze=False,
                             sharex=True)
    for col_t, row_t, trace, mapping in panels:
        ax = axes[rows.index(row_t)][cols.index(col_t)]
        K, R = trace.shape[1:]
        x = np.arange(trace.shape[0])
        for g in range(K):
            for r in range(R):
                right = mapping[g] == r
                ax.plot(x, trace[:, g, r], color='tab:green' if right else 'tab:red', lw=1.0 if right else 0.7,
                        alpha=0.9 if right else 0.6, zorder=3 if right else 2)
        ax.axhline(0, color='grey', lw=0.5)
        ax.set_title(f'{col_t}, {row_t}', fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel('interaction', fontsize=8)
    for row in axes:
        row[0].set_ylabel('confidence', fontsize=8)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    _save(fig, path)


def curves(series, title, path, ylabel='fraction of rows right', vline=None):
    """series: list of (label, y (N,)); one line each over interactions."""
    fig, ax = plt.subplots(figsize=(6.4, 3.4))
    for label, y in series:
        ax.plot(np.arange(1, len(y) + 1), y, lw=1.2, label=label)
    if vline is not None:
        ax.axvline(vline, color='grey', ls='--', lw=0.8)
    ax.set_xlabel('interaction')
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, 1.02)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc='lower right')
    ax.grid(alpha=0.3)
    fig.tight_layout()
    _save(fig, path)


def accuracy_sweep(table, title, path):
    """table: {learner: [(accuracy, rows_correct_mean), ...]} for one K."""
    fig, ax = plt.subplots(figsize=(6.4, 3.4))
    for label, pts in table.items():
        a, y = zip(*sorted(pts))
        ax.plot(a, y, marker='o', ms=3, lw=1.2, label=label)
    ax.set_xlabel('recognition accuracy')
    ax.set_ylabel('rows right after 500 interactions')
    ax.set_ylim(0, 1.02)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    _save(fig, path)
