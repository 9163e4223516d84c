"""The classifier seam (gesture_learning.classifier KINDS): classifier.yaml's `kind` picks the class that reads
and computes it, a file without one is the rprop_mlp of before, and kind lda is scikit-learn's shrinkage LDA stored
as its decision function. Bad files and settings are errors naming the file (or --set) and the field."""
import os

import numpy as np
import pytest
import yaml

from gesture_learning import classifier, yaml_text
from gesture_learning.evolution import bank

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, 'test', 'data', 'recognition')
PS = {'time_bins': 1, 'vertices': ['left_hand', 'right_hand'], 'spread': False}   # 4 values


def _settings(**kw):
    return dict(bank.load_settings(None)['classifier'], **kw)


def _data(k, n=60, d=6, seed=0):
    rng = np.random.default_rng(seed)
    F = rng.normal(size=(n, d))
    y = np.arange(n) % k
    F[:, 0] += y
    F[:, -1] -= y
    return F, y


def _write(tmp_path, doc, name='classifier.yaml'):
    p = tmp_path / name
    p.write_text(yaml_text.dump(doc, default_flow_style=None))
    return str(p)


def test_kinds_are_one_table_and_the_settings_choices():
    assert list(classifier.KINDS) == ['rprop_mlp', 'lda']
    assert bank.EVOLUTION.default('classifier.kind') == 'rprop_mlp'
    assert classifier.make_classifier('lda') is classifier.Lda
    with pytest.raises(ValueError, match="unknown classifier kind 'svm'; known: rprop_mlp, lda"):
        classifier.make_classifier('svm')


def test_a_file_without_kind_is_the_rprop_mlp():
    m = classifier.read(os.path.join(DATA, 'classifier.yaml'))
    assert 'kind' not in m and classifier.kind_of(m) == 'rprop_mlp'
    F = np.random.default_rng(1).normal(size=(5, m['inputs']))
    np.testing.assert_array_equal(classifier.predict_proba(m, F),
                                  classifier.predict_proba(dict(m, kind='rprop_mlp'), F))


@pytest.mark.parametrize('k', [2, 3])
@pytest.mark.parametrize('inputs_from', classifier.LDA_INPUTS)
def test_lda_file_gives_sklearns_probabilities(tmp_path, k, inputs_from):
    F, y = _data(k)
    names = [f'c{i}' for i in range(k)]
    model, curve = classifier.train(F, y, names, _settings(kind='lda', lda_inputs=inputs_from), 1,
                                    watch=(F[:10], y[:10]), pose_summary_settings=PS)
    assert model['kind'] == 'lda' and model['inputs'] == (4 if inputs_from == 'pose_summary' else 6)
    assert len(model['coef']) == k and len(model['intercept']) == k
    assert curve['train_accuracy'] and curve['test_accuracy']
    path = str(tmp_path / 'classifier.yaml')
    classifier.write(path, model)
    back = classifier.read(path)
    assert back['pose_summary'] == dict(PS)
    sk = classifier.train.last_lda
    X = F[:, -model['inputs']:]
    np.testing.assert_allclose(classifier.predict_proba(back, F), sk.predict_proba(X), atol=1e-12, rtol=0)
    assert (classifier.predict_proba(back, F).argmax(1) == sk.predict(X)).all()


def test_lda_on_the_pose_summary_alone_ignores_the_detectors():
    F, y = _data(3)
    model, _ = classifier.train(F, y, ['a', 'b', 'c'], _settings(kind='lda', lda_inputs='pose_summary'), 1,
                                pose_summary_settings=PS)
    G = F.copy()
    G[:, :2] = 99.0
    np.testing.assert_array_equal(classifier.predict_proba(model, F), classifier.predict_proba(model, G))
    with pytest.raises(ValueError, match='pose summary'):
        classifier.train(F, y, ['a', 'b', 'c'], _settings(kind='lda', lda_inputs='pose_summary'), 1)


def test_lda_needs_every_class_in_its_training_data():
    F, y = _data(3)
    with pytest.raises(ValueError, match='no example of c'):
        classifier.train(F[y < 2], y[y < 2], ['a', 'b', 'c'], _settings(kind='lda'), 1)


def test_settings_take_the_kind_and_refuse_bad_ones():
    s = bank.load_settings(None, {'classifier': {'kind': 'lda', 'lda_inputs': 'pose_summary'}})
    assert s['classifier']['kind'] == 'lda'
    with pytest.raises(bank.SettingsError, match=r"--set.*classifier\.kind"):
        bank.load_settings(None, {'classifier': {'kind': 'svm'}})
    with pytest.raises(bank.SettingsError, match=r"--set.*classifier\.lda_inputs"):
        bank.load_settings(None, {'classifier': {'kind': 'lda', 'lda_inputs': 'detectors'}})
    with pytest.raises(bank.SettingsError, match=r"classifier\.lda_inputs' is pose_summary, but pose_summary"):
        bank.load_settings(None, {'classifier': {'kind': 'lda', 'lda_inputs': 'pose_summary'},
                                  'pose_summary': {'time_bins': 0}})


def _lda_doc():
    with open(os.path.join(DATA, 'classifier_lda.yaml')) as f:
        return yaml.safe_load(f)


@pytest.mark.parametrize('change, field', [
    ({'kind': 'svm'}, "field 'kind': unknown kind 'svm'; known: rprop_mlp, lda"),
    ({'kind': ['lda']}, "field 'kind'"),
    ({'coef': None}, "field 'coef'"),
    ({'intercept': [0.0, 1.0]}, "field 'intercept'"),
    ({'inputs_from': 'detectors'}, "field 'inputs_from'"),
    ({'inputs': 6}, "field 'input_scale'"),
    ({'inputs_from': 'pose_summary'}, "field 'inputs': the model reads the pose summary alone"),
    ({'class_names': ['hit', 'hug']}, "field 'coef': has 3 rows but class_names lists 2"),
    ({'pose_summary': {'vertices': ['left_hand']}}, "field 'pose_summary.time_bins': missing"),
])
def test_bad_lda_files_name_the_file_and_field(tmp_path, change, field):
    path = _write(tmp_path, dict(_lda_doc(), **change))
    with pytest.raises(classifier.ModelError, match='^' + path + ': ' + field.replace('(', r'\(').replace(')', r'\)')
                       .replace('[', r'\[')):
        classifier.read(path)


def test_missing_lda_fields_are_named(tmp_path):
    for field in ('coef', 'intercept', 'input_scale', 'inputs', 'class_names'):
        doc = _lda_doc()
        del doc[field]
        path = _write(tmp_path, doc, f'{field}.yaml')
        with pytest.raises(classifier.ModelError, match=f"^{path}: field '{field}' is missing"):
            classifier.read(path)


def test_overflowing_lda_decisions_are_an_error(tmp_path):
    doc = _lda_doc()
    doc['coef'] = [[1e308] * 5, [1e308] * 5, [0.0] * 5]
    path = _write(tmp_path, doc)
    m = classifier.read(path)
    with pytest.raises(classifier.ModelError, match=f'^{path}: .* not finite'):
        classifier.predict_proba(m, np.ones((1, 5)), source=path)


@pytest.mark.parametrize('tool', ['evaluate_dataset', 'evolve_detectors'])
def test_tools_refuse_an_unknown_kind_naming_the_key(tmp_path, tool):
    import subprocess
    import sys
    out = ['--json', str(tmp_path / 'o.json'), '--protocol', 'kfold:2'] if tool == 'evaluate_dataset' else \
        ['--out', str(tmp_path / 'out')]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, 'src'), os.path.join(ROOT, '.pydeps'),
                                                       os.environ.get('PYTHONPATH', '')]))
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', tool), '--data',
                        os.path.join(DATA, 'tiny_dataset'), '--quiet', '--set', 'classifier.kind=svm'] + out,
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 1 and "--set: field 'classifier.kind'" in p.stderr and 'svm' in p.stderr, p.stderr[-2000:]
    assert 'Traceback' not in p.stderr
