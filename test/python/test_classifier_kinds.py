"""The classifier seam (gesture_learning.classifier KINDS): classifier.yaml's `kind` picks the class that reads
and computes it, a file without one is the rprop_mlp of before, kind lda is scikit-learn's shrinkage LDA stored
as its decision function, and kind dtw_kernel a logistic regression over DTW similarities to prototype sequences
stored beside it. Bad files and settings are errors naming the file (or --set) and the field."""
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
    assert list(classifier.KINDS) == ['rprop_mlp', 'lda', 'dtw_kernel']
    assert bank.EVOLUTION.default('classifier.kind') == 'rprop_mlp'
    assert classifier.make_classifier('lda') is classifier.Lda
    with pytest.raises(ValueError, match="unknown classifier kind 'svm'; known: rprop_mlp, lda, dtw_kernel"):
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
    ({'kind': 'svm'}, "field 'kind': unknown kind 'svm'; known: rprop_mlp, lda, dtw_kernel"),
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


# --- kind dtw_kernel -------------------------------------------------------------------------------------------

def _sequences(k, n=36, seed=0):
    """n labelled sequences of 30-70 frames, 34 columns: class c moves two columns along its own curve."""
    rng = np.random.default_rng(seed)
    y = np.arange(n) % k
    out = []
    for c in y:
        t = np.linspace(0.0, 1.0, int(rng.integers(30, 70)))
        m = rng.normal(0, 0.05, (len(t), 34)).astype(np.float32)
        m[:, 19] += np.sin((c + 1) * 3.0 * t)
        m[:, 22] += 2.0 * np.cos((c % 2 + 1) * 2.0 * t)
        m[:, 30] = 1.0                   # a constant column (subject_found)
        out.append(m)
    return out, y


@pytest.mark.parametrize('k', [2, 3])
def test_dtw_kernel_file_gives_sklearns_probabilities(tmp_path, k):
    seqs, y = _sequences(k)
    names = [f'c{i}' for i in range(k)]
    model, curve = classifier.train(None, y, names, _settings(kind='dtw_kernel'), 1, sequences=seqs)
    assert model['kind'] == 'dtw_kernel' and model['inputs'] == 34 and model['prototypes'] == len(seqs)
    assert len(model['coef']) == k and len(model['coef'][0]) == len(seqs) and model['sigma'] > 0
    assert curve['train_accuracy'] == [1.0]
    path = str(tmp_path / 'classifier.yaml')
    classifier.write(path, model)
    assert sorted(os.listdir(tmp_path)) == ['classifier.yaml', 'prototypes.yaml']
    with open(path) as f:
        assert classifier.PROTOTYPES_KEY not in yaml.safe_load(f)    # the sequences live in prototypes.yaml only
    back = classifier.read(path)
    np.testing.assert_array_equal(back[classifier.PROTOTYPES_KEY]['sequences'],
                                  model[classifier.PROTOTYPES_KEY]['sequences'])
    test, y_test = _sequences(k, n=12, seed=5)
    p = classifier.predict_proba(back, None, sequences=test)
    np.testing.assert_allclose(p, classifier.predict_proba(model, None, sequences=test), atol=0, rtol=0)
    lr = classifier.train.last_logistic
    np.testing.assert_allclose(p, lr.predict_proba(classifier.DtwKernel.similarities(back, test)), atol=1e-12)
    assert (p.argmax(1) == y_test).mean() >= 0.9


def test_dtw_kernel_distance_is_the_dtw_baselines_on_resampled_scaled_sequences():
    from gesture_learning import baselines
    seqs, y = _sequences(2, n=12)
    model, _ = classifier.train(None, y, ['a', 'b'], _settings(kind='dtw_kernel', dtw_frames=8), 1, sequences=seqs)
    x = classifier.prepare_sequence(model, seqs[3])
    assert x.shape == (8, 34) and x.dtype == np.float32
    protos = model[classifier.PROTOTYPES_KEY]['sequences']
    d = np.array([baselines.dtw_distance(x, q, model['band_fraction']) for q in protos])
    np.testing.assert_allclose(classifier.DtwKernel.similarities(model, [seqs[3]])[0],
                               np.exp(-d / model['sigma']), rtol=1e-15)
    assert classifier.DtwKernel.similarities(model, [seqs[3]])[0][3] == 1.0   # itself a prototype: distance 0
    # the constant column is left unscaled (scale 1), the others are standardised
    assert model['column_scale'][30][0] == 1.0 and model['column_scale'][19][0] != 1.0


def test_dtw_kernel_prototypes_per_class_keeps_medoids():
    seqs, y = _sequences(3, n=30)
    model, _ = classifier.train(None, y, ['a', 'b', 'c'], _settings(kind='dtw_kernel', dtw_prototypes_per_class=2),
                                1, sequences=seqs)
    labels = model[classifier.PROTOTYPES_KEY]['labels']
    assert model['prototypes'] == 6 and sorted(labels) == ['a', 'a', 'b', 'b', 'c', 'c']
    again, _ = classifier.train(None, y, ['a', 'b', 'c'], _settings(kind='dtw_kernel', dtw_prototypes_per_class=2),
                                1, sequences=seqs)
    assert classifier.to_yaml(again) == classifier.to_yaml(model)     # same seed, same model
    np.testing.assert_array_equal(again[classifier.PROTOTYPES_KEY]['sequences'],
                                  model[classifier.PROTOTYPES_KEY]['sequences'])
    # the medoid of a class is the member with the least summed distance to the others
    D = np.array([[1.0 if i != j else 0.0 for j in range(4)] for i in range(4)])
    D[0, 1:] = D[1:, 0] = 0.5
    assert classifier._medoids(D, np.arange(4), 1) == [0]


def test_dtw_kernel_needs_sequences_and_every_class():
    seqs, y = _sequences(3)
    with pytest.raises(ValueError, match='needs the feature-graph sequences'):
        classifier.train(np.zeros((len(y), 3)), y, ['a', 'b', 'c'], _settings(kind='dtw_kernel'), 1)
    with pytest.raises(ValueError, match='no example of c'):
        classifier.train(None, y[y < 2], ['a', 'b', 'c'], _settings(kind='dtw_kernel'), 1,
                         sequences=[s for s, c in zip(seqs, y) if c < 2])
    assert classifier.needs_sequences('dtw_kernel') and not classifier.needs_sequences('lda')


def _dtw_model(tmp_path):
    seqs, y = _sequences(2, n=12)
    model, _ = classifier.train(None, y, ['hit', 'hug'], _settings(kind='dtw_kernel', dtw_frames=6,
                                                                   validation_folds=0), 1, sequences=seqs)
    path = str(tmp_path / 'classifier.yaml')
    classifier.write(path, model)
    with open(path) as f:
        doc = yaml.safe_load(f)
    with open(tmp_path / 'prototypes.yaml') as f:
        protos = f.read()
    return path, doc, protos


@pytest.mark.parametrize('change, field', [
    ({'inputs': 33}, "field 'inputs': dtw_kernel reads the 34 columns"),
    ({'frames': 1}, "field 'frames'"),
    ({'sigma': 0.0}, "field 'sigma': must be positive"),
    ({'band_fraction': -1}, "field 'band_fraction'"),
    ({'prototypes': 11}, r"field 'coef\[0\]': expected a list of 11 numbers"),
    ({'prototypes_file': '../prototypes.yaml'}, "field 'prototypes_file'"),
    ({'prototypes_file': 'other.yaml'}, "field 'prototypes_file': .*other.yaml is missing"),
    ({'intercept': [0.0]}, "field 'intercept'"),
    ({'pose_summary': {'time_bins': 1, 'vertices': ['left_hand']}}, "field 'pose_scale' is missing"),
    ({'pose_summary': {'time_bins': 1, 'vertices': ['left_hand']}, 'pose_scale': [[1.0, 0.0]] * 2},
     r"field 'coef\[0\]': expected a list of 14 numbers"),
])
def test_bad_dtw_kernel_files_name_the_file_and_field(tmp_path, change, field):
    path, doc, _ = _dtw_model(tmp_path)
    bad = _write(tmp_path, dict(doc, **change), 'bad.yaml')
    with pytest.raises(classifier.ModelError, match='^' + bad + ': ' + field):
        classifier.read(bad)


@pytest.mark.parametrize('edit, field', [
    (lambda t: t.split('sequences:')[0] + 'sequences:\n', "field 'sequences'"),                   # no prototypes
    (lambda t: t[:t.rindex('  - [')], "field 'sequences': expected 12 prototypes"),             # truncated: one less
    (lambda t: t.replace('columns: 34', 'columns: 33'), "field 'columns': is 33"),
    (lambda t: t.replace('frames: 6', 'frames: 7'), "field 'frames': is 7"),
    (lambda t: t.replace('labels: [hit', 'labels: [wave', 1), "field 'labels'"),
    (lambda t: t.replace('format: gesture_learning/prototypes', 'format: gesture_learning/sequence'),
     "field 'format'"),
    (lambda t: t[:t.rindex(', ')] + ']\n', "field 'sequences\\[11\\]': expected a list of 204 numbers"),  # a value cut
])
def test_bad_prototype_files_name_the_file_and_field(tmp_path, edit, field):
    path, _, protos = _dtw_model(tmp_path)
    (tmp_path / 'prototypes.yaml').write_text(edit(protos))
    with pytest.raises(classifier.ModelError, match='^' + str(tmp_path / 'prototypes.yaml') + ': ' + field):
        classifier.read(path)


def test_a_missing_prototype_file_is_named(tmp_path):
    path, _, _ = _dtw_model(tmp_path)
    os.remove(tmp_path / 'prototypes.yaml')
    with pytest.raises(classifier.ModelError, match=f"^{path}: field 'prototypes_file': .*prototypes.yaml is missing"):
        classifier.read(path)


def _matrix_only(tmp_path):
    import shutil
    data = tmp_path / 'matrix_only'
    shutil.copytree(os.path.join(DATA, 'tiny_dataset'), data)
    shutil.rmtree(data / 'sequences')
    return str(data)


@pytest.mark.parametrize('tool', ['evaluate_dataset', 'evolve_detectors'])
def test_a_sequence_kind_is_refused_on_a_matrix_only_dataset(tmp_path, tool):
    import subprocess
    import sys
    data = _matrix_only(tmp_path)
    out = ['--json', str(tmp_path / 'o.json'), '--protocol', 'kfold:2'] if tool == 'evaluate_dataset' else \
        ['--out', str(tmp_path / 'out')]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, 'src'), os.path.join(ROOT, '.pydeps'),
                                                       os.environ.get('PYTHONPATH', '')]))
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', tool), '--data', data, '--quiet',
                        '--set', 'classifier.kind=dtw_kernel', '--set', 'bank.detectors=2',
                        '--set', 'bank.generations=1', '--set', 'substrate.size=4'] + out,
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 1, p.stderr[-2000:]
    assert f"{data}: no sequences/ folder" in p.stderr and "field 'classifier.kind' is dtw_kernel" in p.stderr, \
        p.stderr[-2000:]
    assert 'Traceback' not in p.stderr and not os.path.exists(tmp_path / 'o.json')


def test_evaluate_trains_and_tests_dtw_kernel_on_the_sequences():
    from gesture_learning.evolution import evaluate
    s = bank.load_settings(None, {'classifier': {'kind': 'dtw_kernel', 'validation_folds': 0},
                                  'bank': {'detectors': 2, 'generations': 1}, 'substrate': {'size': 4}})
    r = evaluate.evaluate(os.path.join(DATA, 'tiny_dataset'), 'kfold:3', 1, s, progress=False)
    assert r['classifier_kind'] == 'dtw_kernel' and 0.0 <= r['accuracy_mean'] <= 1.0
    assert sum(map(sum, r['confusion'])) == 6


def test_dtw_kernel_with_the_pose_summary_reads_it_after_the_similarities(tmp_path):
    seqs, y = _sequences(3, n=24)
    ps = {'time_bins': 2, 'vertices': ['left_hand', 'right_hand'], 'spread': True}     # 16 values
    s = _settings(kind='dtw_kernel', dtw_pose_summary=True, validation_folds=0)
    model, _ = classifier.train(None, y, ['a', 'b', 'c'], s, 1, sequences=seqs, pose_summary_settings=ps)
    assert len(model['coef'][0]) == 24 + 16 and len(model['pose_scale']) == 16
    path = str(tmp_path / 'classifier.yaml')
    classifier.write(path, model)
    back = classifier.read(path)
    K = classifier.DtwKernel.similarities(back, seqs)
    assert K.shape == (24, 40)
    np.testing.assert_allclose(classifier.predict_proba(back, None, sequences=seqs),
                               classifier.train.last_logistic.predict_proba(K), atol=1e-12)
    with pytest.raises(ValueError, match='dtw_pose_summary is true, but pose_summary.time_bins is 0'):
        classifier.train(None, y, ['a', 'b', 'c'], s, 1, sequences=seqs, pose_summary_settings={'time_bins': 0})
