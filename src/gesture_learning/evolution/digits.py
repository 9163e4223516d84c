"""scikit-learn's 8x8 digits as a dataset folder (the thesis' reduced-MNIST experiment, §6.4)."""
from .. import datasets


def write_digits(folder: str, limit: int = 0) -> int:
    from sklearn.datasets import load_digits  # shipped with scikit-learn: no download
    d = load_digits()
    n = len(d.target) if limit <= 0 else min(limit, len(d.target))
    files = [f'{i:04d}.yaml' for i in range(n)]
    labels = [str(int(t)) for t in d.target[:n]]
    datasets.write_dataset(folder, files, labels, [d.images[i].astype('float32') for i in range(n)])
    return n
