"""Dataset I/O (Python side): legacy files, round trips, and clear errors on broken files."""
import os
import subprocess

import numpy as np
import pytest
import yaml

from gesture_learning import yaml_text
from gesture_learning import datasets
from gesture_learning.datasets import DatasetError
from package_tools import built_tool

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


# 3 x 3 matrices as OpenCV 2/3 wrote them and as people edited them: no '---', keys in another order, data over
# several lines, a comment, deeper indentation, Windows line ends. Every value differs, so that a value read from the
# wrong place shows.
_VALUES = [[-4.5, 0.25, 3.0], [1.0e+00, -2.75, 0.5], [4.0, -1.25, 2.0]]


def _legacy_variants():
    data = ', '.join(repr(x) for r in _VALUES for x in r)
    return {
        'no_dashes.txt': ('%YAML:1.0\nmat: !!opencv-matrix\n   cols: 3\n'
                          '   data: [ -4.5, 2.5e-01, 3.,\n       1.00000000e+00, -2.75, 0.5,\n       4., -1.25, 2. ]\n'
                          '   dt: f\n   rows: 3\n'),
        'comment_data_first.txt': (f'%YAML:1.0\n# written by hand\n---\nmat: !!opencv-matrix\n'
                                   f'      data: [ {data} ]\n      rows: 3\n      dt: f\n      cols: 3\n'),
        'crlf.txt': (f'%YAML:1.0\r\nmat: !!opencv-matrix\r\n   dt: f\r\n   rows: 3\r\n   cols: 3\r\n'
                     f'   data: [ {data} ]\r\n'),
        'canonical.yaml': (f'%YAML:1.0\n---\nmat: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: f\n'
                           f'   data: [ {data} ]\n'),
    }


_SCALE = 0.1   # detector i: tanh(0.1 * x_i), invertible and far from saturation for |x| <= 5


def _write_cell_reader_model(folder):
    """A model whose class probabilities give back the matrix it was given: substrate 3 (a 3 x 3 matrix is not
    resized), no normalisation, detector i = tanh(_SCALE * cell i), the logit of class cell<i> = detector i and that
    of class 'zero' = 0, softmax at t = 1. Then cell i = atanh(log(p_i / p_zero)) / _SCALE."""
    det = {'format': 'gesture_learning/detectors', 'version': 1, 'substrate_size': 3,
           'preprocessing': {'resize': 'inter_area', 'normalisation': 'none'}, 'activation': 'tanh', 'seed': 0,
           'detectors': [{'id': i, 'bias': 0.0, 'weights': [_SCALE if k == i else 0.0 for k in range(9)]}
                         for i in range(9)]}
    clf = {'format': 'gesture_learning/classifier', 'version': 1,
           'class_names': [f'cell{i}' for i in range(9)] + ['zero'], 'inputs': 9,
           'input_scale': [[1.0, 0.0]] * 9,
           'layers': [{'activation': 'identity', 'weights': [[1.0 if k == j else 0.0 for k in range(9)]
                                                              for j in range(10)], 'bias': [0.0] * 10}],
           'output_scale': [[1.0, 0.0]] * 10, 'probabilities': {'method': 'softmax', 'temperature': 1.0}}
    paths = folder / 'detectors.yaml', folder / 'classifier.yaml'
    for path, doc in zip(paths, (det, clf)):
        path.write_text(yaml_text.dump(doc, sort_keys=False))
    return [str(p) for p in paths]


def test_python_and_cpp_normalise_alike(tmp_path):
    """The Python reader and the C++ one (common/legacy_yaml.cpp, through the built tools classify_dataset and
    dataset_info) read legacy files to the same matrices, and refuse a broken one with the same message."""
    classify, info = built_tool('classify_dataset'), built_tool('dataset_info')
    folder = tmp_path / 'legacy'
    folder.mkdir()
    variants = _legacy_variants()
    for name, text in variants.items():
        (folder / name).write_bytes(text.encode())
    (folder / 'labels.csv').write_text('file,label\n' + ''.join(f'{name},zero\n' for name in variants))
    ds = datasets.read_dataset(str(folder))
    for name, m in zip(ds.files, ds.matrices):
        np.testing.assert_array_equal(m, np.float32(_VALUES), err_msg=f'Python read {name}')
    out = subprocess.run([classify, str(folder)] + _write_cell_reader_model(tmp_path), capture_output=True,
                         text=True, check=True).stdout.splitlines()
    assert [line.split(',')[0] for line in out[1:]] == ds.files, out
    for line, m in zip(out[1:], ds.matrices, strict=True):
        p = np.array([float(v) for v in line.split(',')[3:]])
        cpp = (np.arctanh(np.log(p[:9] / p[9])) / _SCALE).reshape(3, 3)
        np.testing.assert_allclose(cpp, m, rtol=0, atol=1e-9, err_msg=f'C++ read {line.split(",")[0]}')
    # a non-square one: both give its shape the same way round
    (tmp_path / 'wide').mkdir()
    write(tmp_path / 'wide', 'w.txt', LEGACY)
    write(tmp_path / 'wide', 'labels.csv', 'file,label\nw.txt,a\n')
    assert datasets.read_dataset(str(tmp_path / 'wide')).matrices[0].shape == (2, 3)
    p = subprocess.run([info, str(tmp_path / 'wide')], capture_output=True, text=True)
    assert p.returncode == 0 and '  size 2x3: 1' in p.stdout.splitlines(), p.stdout + p.stderr
    # a broken one: the same refusal, naming the file, the line and the field
    (tmp_path / 'broken').mkdir()
    bad = write(tmp_path / 'broken', 'b.txt',
                '%YAML:1.0\nmat: !!opencv-matrix\n   cols: 2\n   dt: f\n   data: [ 1., 2. ]\n')
    write(tmp_path / 'broken', 'labels.csv', 'file,label\nb.txt,a\n')
    with pytest.raises(DatasetError) as err:
        datasets.read_dataset(str(tmp_path / 'broken'))
    assert str(err.value) == f"{bad}: matrix at line 2 has no 'rows' field"
    p = subprocess.run([info, str(tmp_path / 'broken')], capture_output=True, text=True)
    assert p.returncode == 1 and str(err.value) in p.stderr, p.stderr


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
