"""Dataset I/O (Python side): legacy files, round trips, and clear errors on broken files."""
import os

import numpy as np
import pytest

from gesture_learning import datasets
from gesture_learning.datasets import DatasetError

LEGACY = ("%YAML:1.0\n"
          "mat: !!opencv-matrix\n"
          "   cols: 3\n"
          "   data: [ 1.00000000e+00, 2.5, -3.,\n"
          "       4., 5.25e-01, 6. ]\n"
          "   dt: f\n"
          "   rows: 2\n")


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_reads_legacy_opencv3_file_with_keys_in_any_order(tmp_path):
    m = datasets.read_matrix(write(tmp_path, '001.txt', LEGACY))
    assert m.shape == (2, 3)
    assert m.dtype == np.float32
    np.testing.assert_allclose(m, [[1, 2.5, -3], [4, 0.525, 6]], rtol=1e-6)


def test_python_and_cpp_normalise_alike(tmp_path):
    canonical = "%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: f\n   data: [ 1. ]\n"
    assert datasets.normalise_legacy_yaml(canonical, 'x') == canonical


def test_round_trip_with_splits(tmp_path):
    rng = np.random.default_rng(3)
    mats = [rng.random((10, 10)).astype(np.float32) for _ in range(6)]
    files = [f'm{i}.yaml' for i in range(6)]
    labels = ['hit' if i % 2 == 0 else 'hug' for i in range(6)]
    splits = ['train'] * 4 + ['test'] * 2
    datasets.write_dataset(str(tmp_path / 'ds'), files, labels, mats, splits)
    ds = datasets.read_dataset(str(tmp_path / 'ds'))
    assert ds.files == files and ds.labels == labels and ds.splits == splits
    assert ds.class_names == ['hit', 'hug']
    for a, b in zip(ds.matrices, mats):
        np.testing.assert_array_equal(a, b)
    assert ds.stacked().shape == (6, 10, 10)


@pytest.mark.parametrize('name,text,expected', [
    ('empty.yaml', '', 'empty'),
    ('not_yaml.yaml', 'hello world\n', 'no %YAML header'),
    ('no_mat.yaml', '%YAML:1.0\n---\nother: 3\n', "no 'mat' node"),
    ('count.yaml', '%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: f\n   data: [ 1., 2., 3. ]\n',
     'holds 3'),
    ('no_rows.yaml', '%YAML:1.0\nmat: !!opencv-matrix\n   cols: 2\n   dt: f\n   data: [ 1., 2. ]\n', "no 'rows'"),
    ('unclosed.yaml', '%YAML:1.0\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: f\n   data: [ 1., 2.\n',
     'not a closed'),
    ('nan.yaml', '%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: f\n   data: [ 1., .Nan ]\n',
     'NaN'),
    ('garbage.yaml', '%YAML:1.0\n---\nmat: [ [ }\n', ''),
])
def test_rejects_broken_matrix_files(tmp_path, name, text, expected):
    path = write(tmp_path, name, text)
    with pytest.raises(DatasetError) as err:
        datasets.read_matrix(path)
    assert name in str(err.value) and expected in str(err.value)


def test_missing_matrix_file_is_named(tmp_path):
    with pytest.raises(DatasetError, match='absent.yaml: cannot open'):
        datasets.read_matrix(str(tmp_path / 'absent.yaml'))


@pytest.mark.parametrize('csv_text,expected', [
    ('name,class\na.yaml,1\n', 'header must be'),
    ('file,label\nb.yaml,1\n', "missing file 'b.yaml'"),
    ('file,label\na.yaml\n', 'expected 2 columns'),
    ('file,label,split\na.yaml,1,validation\n', 'split must be'),
    ('file,label\na.yaml,1\na.yaml,2\n', 'listed twice'),
    ('file,label\n', 'lists no matrices'),
    ('file,label\na.yaml,\n', 'empty label'),
])
def test_rejects_broken_label_files(tmp_path, csv_text, expected):
    write(tmp_path, 'a.yaml', '%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: f\n   data: [ 1. ]\n')
    write(tmp_path, 'labels.csv', csv_text)
    with pytest.raises(DatasetError) as err:
        datasets.read_dataset(str(tmp_path))
    assert 'labels.csv' in str(err.value) and expected in str(err.value)


def test_mixed_sizes_are_reported_when_stacking(tmp_path):
    datasets.write_dataset(str(tmp_path), ['a.yaml', 'b.yaml'], ['0', '1'], [np.zeros((2, 2)), np.zeros((3, 3))])
    with pytest.raises(DatasetError, match='mixed sizes'):
        datasets.read_dataset(str(tmp_path)).stacked()


def test_cpp_written_file_reads_in_python(tmp_path):
    # the exact text cv::FileStorage writes from C++ for a 1x2 float matrix
    text = ('%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: f\n   data: [ 5.00000000e-01, 2.5e-01 ]\n')
    np.testing.assert_allclose(datasets.read_matrix(write(tmp_path, 'c.yaml', text)), [[0.5, 0.25]])
