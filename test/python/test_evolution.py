"""Detector evolution (HyperNEAT + novelty search), the RPROP classifier and the evaluation tool, on tiny configs."""
import json
import os
import re
import subprocess
import sys
import time

import neat
import numpy as np
import pytest
import yaml

from gesture_learning import classifier, datasets, pose_summary, preprocessing
from gesture_learning.evolution import bank, cppn, evaluate, state
from gesture_learning.evolution.evolve import EvolutionInterrupted, make_neat_config, private_random
from gesture_learning.evolution.novelty import NoveltyArchive, fisher_separation, novelty_scores
from package_tools import built_tool, dask_cluster

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, 'config', 'evolution.yaml')
INI = os.path.join(ROOT, 'config', 'cppn_neat.ini')


def _tool_env():
    """The environment a script of this package runs in from the tests (its sources and .pydeps first)."""
    return dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, 'src'), os.path.join(ROOT, '.pydeps'),
                                                        os.environ.get('PYTHONPATH', '')]))


def read_text(path):
    """The file's text, closed again (open(...).read() leaves closing to the garbage collector)."""
    with open(path) as f:
        return f.read()


def small_ini(tmp_path, pop=16):
    text = re.sub(r'^pop_size\s*=.*$', f'pop_size = {pop}', read_text(INI), flags=re.M)
    p = tmp_path / 'small.ini'
    p.write_text(text)
    return str(p)


def small_settings(tmp_path, **over):
    o = {'substrate': {'size': 6}, 'neat_config': small_ini(tmp_path),
         'bank': {'detectors': 3, 'generations': 6, 'checkpoint_every': 2, 'descriptor_examples': 20},
         'classifier': {'max_iterations': 40, 'validation_folds': 0},
         'pose_summary': {'time_bins': 0}}    # toy datasets are matrices only, without sequences/
    for k, v in over.items():
        o.setdefault(k, {}).update(v)
    return bank.load_settings(CONFIG, o)


def toy_data(n_per_class=12, size=6, seed=0, classes=2):
    """Class c: a bright block at a class-specific place, plus noise."""
    rng = np.random.default_rng(seed)
    mats, labels = [], []
    for c in range(classes):
        for _ in range(n_per_class):
            m = rng.random((size, size)) * 0.3
            r, col = divmod(c * 2, size - 1)
            m[r:r + 3, col:col + 3] += 1.0
            mats.append(m)
            labels.append(c)
    return mats, np.array(labels)


def neat_config():
    return make_neat_config(read_text(INI))


# ---------------------------------------------------------------- CPPN decoding
def test_known_cppn_decodes_to_hand_computed_weights():
    config = neat_config()
    g = config.genome_type(1)
    gc = config.genome_config
    for k in gc.output_keys:
        n = gc.node_gene_type(k)
        n.bias, n.response, n.activation, n.aggregation, n.time_constant = 0.0, 1.0, 'identity', 'sum', 1.0
        g.nodes[k] = n
    # weight output = 1.0 * x ; bias output = 0.5 * bias input
    for (i, o, w, inn) in ((-1, 0, 1.0, 1), (-4, 1, 0.5, 2)):
        c = gc.connection_gene_type((i, o), innovation=inn)
        c.weight, c.enabled = w, True
        g.connections[c.key] = c
    sub = cppn.Substrate(3, weight_threshold=0.2, max_weight=3.0)
    W, b = sub.decode(g, config)
    # x per column is -1, 0, 1: expressed weight sign(x) * (|x| - 0.2) / 0.8 * 3 = -3, 0, 3 on every row
    np.testing.assert_allclose(W.reshape(3, 3), [[-3, 0, 3]] * 3, atol=1e-12)
    # bias: CPPN says 0.5 -> (0.5 - 0.2) / 0.8 * 3 = 1.125
    assert b == pytest.approx(1.125)


@pytest.mark.parametrize('size', [10, 16, 32])
def test_vectorised_decoding_matches_neat_python_network(size):
    config = neat_config()
    pop = neat.Population(config, seed=3)
    genomes = list(pop.population.values())[:8]
    for g in genomes:
        for _ in range(20):
            g.mutate(config.genome_config)
    assert max(g.size()[0] for g in genomes) > 2          # grown, with hidden nodes
    sub = cppn.Substrate(size, 0.2, 1.0)
    W, b = sub.decode_population(genomes, config)
    for i, g in enumerate(genomes):
        w_ref, b_ref = cppn.decode_one_query_at_a_time(g, config, sub)
        np.testing.assert_allclose(W[i], w_ref, atol=1e-12)
        assert b[i] == pytest.approx(b_ref, abs=1e-12)


# ---------------------------------------------------------------- novelty search
def test_novelty_of_a_duplicate_is_lowest():
    rng = np.random.default_rng(1)
    P = rng.random((10, 30))
    P[7] = P[2]
    nov = novelty_scores(P, np.empty((0, 30)), k=3)
    assert set(np.argsort(nov)[:2]) == {2, 7}
    # an archive entry equal to a member lowers that member's novelty the most
    nov2 = novelty_scores(P, P[[5]], k=3)
    assert nov2[5] < nov[5]


def test_archive_threshold_adapts():
    a = NoveltyArchive(threshold=0.5, lower_after=3, lower_factor=0.95, raise_above=2, raise_factor=1.2, max_size=500)
    d = np.zeros((5, 4))
    assert a.update(d, np.full(5, 1.0)) == 5            # 5 > raise_above: too easy
    assert a.threshold == pytest.approx(0.6)
    for _ in range(3):                                 # nothing novel for lower_after generations: too hard
        a.update(d, np.zeros(5))
    assert a.threshold == pytest.approx(0.6 * 0.95)
    assert len(a.entries) == 5


def test_fisher_objective_prefers_a_separating_detector():
    pos = np.array([1, 1, 1, 0, 0, 0], dtype=bool)
    Y = np.array([[1, 0.3], [0.9, -0.2], [1, 0.1], [-1, 0.2], [-0.9, -0.1], [-1, 0.0]])
    f = fisher_separation(Y, pos)
    assert f[0] > 0.9 > f[1]


# ---------------------------------------------------------------- evolution
def test_cppns_grow_and_objective_improves(tmp_path):
    s = small_settings(tmp_path, bank={'detectors': 1, 'generations': 15})
    mats, y = toy_data()
    X = preprocessing.preprocess_all(mats, 6, s['preprocessing'])
    bk = bank.evolve_bank(X, y, s, seed=5, progress=False)
    h = bk['detectors'][0]['history']
    assert len(h) == 15
    assert h[-1]['cppn_nodes_mean'] > h[0]['cppn_nodes_mean']
    assert h[-1]['cppn_nodes_max'] > h[0]['cppn_nodes_max'] == 2          # started without hidden nodes
    # The objective improves under selection. The toy classes are so easy that a random CPPN of generation 0
    # already nearly saturates the best objective (0.9998 of at most 1), so the population's mean objective is
    # what shows it (0.37 at generation 0, 0.74 over the last five with this seed; about 0.1 if selection worked
    # against the objective).
    late = float(np.mean([x['objective_mean'] for x in h[-5:]]))
    assert late > h[0]['objective_mean'] + 0.2, ([x['objective_mean'] for x in h], late)
    # the champion kept is the best detector of all generations, and a later one than the random start
    d = bk['detectors'][0]
    assert d['objective'] == max(x['objective_max'] for x in h)
    assert d['champion_generation'] > 0, d['champion_generation']
    assert d['archive_size'] > 0



def test_objective_subsample_is_stratified_seeded_and_per_detector(tmp_path):
    y = np.array([0] * 10 + [1] * 6)
    assert bank.objective_rows(y, 1.0, 3, 0) is None                     # default: every row
    r0 = bank.objective_rows(y, 0.5, 3, 0)
    assert r0 == bank.objective_rows(y, 0.5, 3, 0)                        # seeded
    assert r0 != bank.objective_rows(y, 0.5, 3, 1)                        # each detector its own view
    assert np.bincount(y[r0]).tolist() == [5, 3]                          # stratified
    assert np.bincount(y[bank.objective_rows(y, 0.01, 3, 0)]).tolist() == [2, 2]   # at least 2 per class
    # the objective really is measured on the subsample: its champions differ from the all-rows run's
    s_all = small_settings(tmp_path, bank={'detectors': 2, 'generations': 4})
    s_sub = small_settings(tmp_path, bank={'detectors': 2, 'generations': 4}, objective={'sample_fraction': 0.3})
    mats, yy = toy_data()
    X = preprocessing.preprocess_all(mats, 6, s_all['preprocessing'])
    a = bank.evolve_bank(X, yy, s_all, seed=5, progress=False)['detectors']
    b = bank.evolve_bank(X, yy, s_sub, seed=5, progress=False)['detectors']
    assert [d['objective'] for d in a] != [d['objective'] for d in b]
    with pytest.raises(bank.SettingsError, match='objective.sample_fraction'):
        small_settings(tmp_path, objective={'sample_fraction': 0})

def _evolve_to_files(tmp_path, name, settings, workers=1, scheduler=None, stop=None, ckpt=None):
    mats, y = toy_data(classes=3, n_per_class=8)
    X = preprocessing.preprocess_all(mats, 6, settings['preprocessing'])
    bk = bank.evolve_bank(X, y, settings, seed=11, workers=workers, scheduler=scheduler, checkpoint_dir=ckpt,
                          progress=False, stop_after_generation=stop)
    path = tmp_path / f'{name}.yaml'
    bank.write_bank(str(path), bk, settings, ['a', 'b', 'c'])
    return path.read_bytes(), bk


def test_same_seed_gives_identical_files_with_1_and_2_workers(tmp_path):
    s = small_settings(tmp_path)
    one, bk = _evolve_to_files(tmp_path, 'one', s, workers=1)
    two, _ = _evolve_to_files(tmp_path, 'two', s, workers=2)
    assert one == two
    other = small_settings(tmp_path)
    mats, y = toy_data(classes=3, n_per_class=8)
    X = preprocessing.preprocess_all(mats, 6, s['preprocessing'])
    bk2 = bank.evolve_bank(X, y, other, seed=12, progress=False)
    assert bk2['detectors'][0]['weights'] != bk['detectors'][0]['weights']     # the seed matters


def test_resume_after_interruption_gives_the_same_files(tmp_path):
    s = small_settings(tmp_path)
    ref, _ = _evolve_to_files(tmp_path, 'ref', s)
    ckpt = str(tmp_path / 'ckpt')
    with pytest.raises(EvolutionInterrupted):                       # detector 1 dies after generation 3
        _evolve_to_files(tmp_path, 'x', s, stop={1: 3}, ckpt=ckpt)
    files = sorted(os.listdir(ckpt))
    assert 'detector_000.result.json' in files and 'detector_001.checkpoint.json' in files
    saved = json.loads(read_text(os.path.join(ckpt, 'detector_001.checkpoint.json')))
    assert saved['neat']['generation'] == 2                          # last checkpoint (every 2 generations)
    resumed, _ = _evolve_to_files(tmp_path, 'resumed', s, ckpt=ckpt)
    assert resumed == ref
    # a checkpoint of another run is refused, not reused
    s2 = small_settings(tmp_path, novelty={'k': 5})
    with pytest.raises(ValueError, match='different run'):
        _evolve_to_files(tmp_path, 'y', s2, ckpt=ckpt)


def test_neat_state_round_trips_through_json():
    config = neat_config()
    import random
    rng = random.Random(2)
    with private_random(rng):
        pop = neat.Population(config)
    for g in pop.population.values():
        g.fitness = 0.5
    text = json.dumps(state.population_to_json(pop, rng))
    rng2 = random.Random(99)
    back = state.population_from_json(json.loads(text), make_neat_config(read_text(INI)), rng2)
    assert json.dumps(state.population_to_json(back, rng2)) == text


def test_neat_draws_only_from_the_private_random():
    import random

    def run(disturb):
        config = neat_config()
        with private_random(random.Random(4)):
            g = next(iter(neat.Population(config).population.values()))
            for _ in range(5):
                if disturb:
                    random.random()           # another thread drawing from the global stream
                g.mutate(config.genome_config)
            return [(c.key, c.weight) for c in g.connections.values()]
    assert run(False) == run(True)


def _dask_child(folder, address, stacks_at):
    """Runs in a process of its own (see the test below): evolves the same bank twice on the cluster at `address`,
    each run with a Client of its own, as evaluate_dataset --scheduler does once per fold. At wall time `stacks_at`
    (time.time(): comparable across processes) it prints its stacks, shortly before the parent would kill it."""
    import faulthandler
    import pathlib
    faulthandler.dump_traceback_later(max(1.0, stacks_at - time.time()), exit=False)
    tmp_path = pathlib.Path(folder)
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 3})
    _evolve_to_files(tmp_path, 'dask', s, scheduler=address)
    _evolve_to_files(tmp_path, 'dask2', s, scheduler=address)


# The Dask test's waits are hang guards, not speed limits. Each is HANG_FACTOR times what its work took on this machine
# just before (so a loaded machine gets longer ones), never shorter than HANG_FLOOR_S, and all of them end before the
# limit the runner puts around one test (_HangBudget), reaping the processes included.
HANG_FACTOR = 20
HANG_FLOOR_S = 120.0
REAP_S = 10.0          # a cluster process that ignores SIGTERM this long is killed
STACKS_LEAD_S = 10.0   # the child prints its stacks this long before its guard ends


class _HangBudget:
    """Deadlines of one test inside the limit around it: pytest's faulthandler_timeout (scripts/setup/run_tests.sh
    sets it, 300 s by default: a test running longer is reported as hanging, with the parent's stacks only), counted
    from the creation of this object at the start of the test. `reserve` seconds are kept for reaping and reporting.
    Without such a limit (a plain pytest run) only the derived guards apply; a limit too short for them shortens
    them (the test then fails rather than outlive the limit)."""

    def __init__(self, config, reserve):
        limit = float(config.getini('faulthandler_timeout') or 0.0)
        self.end = time.monotonic() + limit - reserve if limit > 0 else float('inf')

    def guard(self, measured_s):
        """Seconds to wait for work that took `measured_s` when done by itself: generous, within the budget."""
        return max(0.0, min(max(HANG_FLOOR_S, HANG_FACTOR * measured_s), self.end - time.monotonic()))


def _dask_cluster(tmp_path, budget, measured_s):
    """package_tools.dask_cluster with one worker, logging to tmp_path/dask.log; the wait for the scheduler is
    budget.guard(measured_s)."""
    return dask_cluster(tmp_path / 'dask.log', budget.guard(measured_s), _tool_env(), workers=1, reap_s=REAP_S)


def _dask_log(tmp_path):
    return (tmp_path / 'dask.log').read_text()[-3000:]


def test_dask_path_runs_and_matches_local(tmp_path, request):
    pytest.importorskip('distributed')
    import multiprocessing
    budget = _HangBudget(request.config, reserve=3 * REAP_S)   # the two cluster processes and the child
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 3})
    t0 = time.monotonic()
    local, _ = _evolve_to_files(tmp_path, 'local', s)
    local_s = time.monotonic() - t0
    # the scheduler's start (a Python process importing distributed) is measured against the in-process run
    with _dask_cluster(tmp_path, budget, local_s) as (address, started_s):
        # The client runs in a child process as well: a hang becomes a failure of this test, with the child's
        # stacks on stderr, and nothing of earlier tests' threads shares its interpreter. Its work: start like the
        # scheduler did (and the worker does), then evolve the bank twice.
        guard = budget.guard(started_s + 2 * local_s)
        stacks_at = time.time() + max(1.0, guard - STACKS_LEAD_S)
        child = multiprocessing.get_context('spawn').Process(target=_dask_child,
                                                             args=(str(tmp_path), address, stacks_at))
        child.start()
        child.join(guard)
        if child.is_alive():
            child.kill()
            child.join(REAP_S)
            pytest.fail(f'the Dask path did not finish within {guard:.0f} s (the same bank took {local_s:.1f} s '
                        f'in-process, the scheduler {started_s:.1f} s to start; stacks above; cluster log: '
                        f'{_dask_log(tmp_path)})')
        assert child.exitcode == 0, (f'the Dask child failed (exit {child.exitcode}; its traceback is above; '
                                     f'cluster log: {_dask_log(tmp_path)})')
    assert (tmp_path / 'dask.yaml').read_bytes() == local == (tmp_path / 'dask2.yaml').read_bytes()


def test_bank_distinct_count():
    Y = np.array([[1, 1, 2, 0.0], [2, 2, 4, 0.0], [3, 3, 1, 0.0]])   # col 1 copies col 0; col 3 constant
    assert bank.count_distinct(Y, 0.98) == 3


def test_detectors_yaml_follows_model_formats(tmp_path):
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 2})
    text, bk = _evolve_to_files(tmp_path, 'fmt', s)
    doc = yaml.safe_load(text)
    assert list(doc)[:7] == ['format', 'version', 'substrate_size', 'preprocessing', 'activation', 'seed',
                             'detectors']
    assert doc['format'] == 'gesture_learning/detectors' and doc['version'] == 1 and doc['activation'] == 'tanh'
    assert doc['preprocessing'] == {'resize': 'inter_area', 'normalisation': 'minmax'}
    assert len(doc['detectors'][0]['weights']) == 36
    rb = bank.read_bank(str(tmp_path / 'fmt.yaml'))
    assert rb['W'].tolist() == [r['weights'] for r in bk['detectors']]     # repr precision: exact round trip


# ---------------------------------------------------------------- classifier
@pytest.mark.parametrize('loss', ['cross_entropy', 'squared_error'])
def test_rprop_reduces_error_on_a_separable_toy_set(loss):
    rng = np.random.default_rng(0)
    X = rng.normal(size=(60, 4))
    y = (X[:, 0] + 0.5 * X[:, 1] > 0).astype(int)
    s = bank.load_settings(CONFIG)['classifier']
    s = dict(s, max_iterations=100, validation_folds=0, loss=loss, curve_every=1)
    model, curve = classifier.train(X, y, ['neg', 'pos'], s, seed=1)
    assert curve['train_error'][-1] < 0.5 * curve['train_error'][0]
    assert curve['train_accuracy'][-1] >= 0.95
    p = classifier.predict_proba(model, X)
    np.testing.assert_allclose(p.sum(1), 1.0)
    assert (p.argmax(1) == y).mean() >= 0.95
    assert model['trained_with']['loss'] == loss
    if loss == 'squared_error':  # the YAML contract reproduces OpenCV's own forward pass
        _, out = classifier.train.last_mlp.predict(X.astype(np.float32))
        np.testing.assert_allclose(classifier.scaled_outputs(model, X), out, atol=1e-5)
    else:  # a linear output layer: its softmax is the probability the loss fitted (t = 1)
        assert model['layers'][-1]['activation'] == 'identity' and model['probabilities']['temperature'] == 1.0


def test_cross_entropy_gradient_matches_finite_differences():
    """The hand-written backward pass (sigmoid_sym hidden layer, softmax, L2) against central differences."""
    rng = np.random.default_rng(4)
    F, y = rng.normal(size=(12, 3)), rng.integers(0, 3, 12)
    s = dict(bank.load_settings(CONFIG)['classifier'], alpha=0.8, beta=1.3, l2_penalty=0.7, rprop_dw0=1e-9)
    net = classifier.RpropSoftmaxMLP(F, [4], 3, s, seed=2)

    def penalised_loss():
        return net.loss(F, y) * len(y) + 0.5 * net.l2 * sum(float((W ** 2).sum()) for W in net.W)
    W0 = [W.copy() for W in net.W]
    net.fit(F, y, 1)  # with steps of 1e-9 the update is negligible; last_gradient holds the gradient at W0
    grad = [g.copy() for g in net.last_gradient[:len(net.W)]]
    net.W = [W.copy() for W in W0]
    for li, (i, j) in ((0, (1, 2)), (0, (3, 0)), (1, (2, 1))):
        h = 1e-6
        net.W[li][i, j] += h
        up = penalised_loss()
        net.W[li][i, j] -= 2 * h
        down = penalised_loss()
        net.W[li][i, j] += h
        assert grad[li][i, j] == pytest.approx((up - down) / (2 * h), rel=1e-4, abs=1e-7)


def first_layer_norms_with_one_useful_input(loss, variants):
    """Few examples (40), many useless inputs (29 of 30): the squared first-layer weights the classifier of `loss`
    learns under each settings override of `variants`."""
    rng = np.random.default_rng(0)
    X = rng.normal(size=(40, 30))
    y = (X[:, 0] > 0).astype(int)
    s = dict(bank.load_settings(CONFIG)['classifier'], max_iterations=200, validation_folds=0, hidden_layers=[8],
             loss=loss)
    return [float(np.square(classifier.train(X, y, ['neg', 'pos'], dict(s, **v), seed=1)[0]['layers'][0]['weights'])
                  .sum()) for v in variants]


def test_l2_penalty_shrinks_the_weights():
    """The penalty keeps the weights on the useless inputs small."""
    norms = first_layer_norms_with_one_useful_input('cross_entropy', [{'l2_penalty': 0.0}, {'l2_penalty': 3.0}])
    assert norms[1] < 0.5 * norms[0]


def test_input_noise_appends_seeded_jittered_copies_scaled_per_input():
    rng = np.random.default_rng(3)
    F = np.column_stack([rng.normal(0, 1, 200), rng.normal(5, 10, 200), np.full(200, 2.0)]).astype(np.float32)
    y = rng.integers(0, 2, 200)
    Fn, yn = classifier.with_input_noise(F, y, 3, 0.2, seed=7)
    assert Fn.shape == (800, 3) and yn.tolist() == y.tolist() * 4
    np.testing.assert_array_equal(Fn[:200], F)                  # the examples themselves come first, untouched
    jitter = Fn[200:] - np.tile(F, (3, 1))
    np.testing.assert_allclose(jitter.std(0)[:2] / F.std(0)[:2], 0.2, rtol=0.1)   # relative to each input's spread
    assert not jitter[:, 2].any()                               # a constant input stays constant
    np.testing.assert_array_equal(classifier.with_input_noise(F, y, 3, 0.2, seed=7)[0], Fn)
    assert not np.array_equal(classifier.with_input_noise(F, y, 3, 0.2, seed=8)[0], Fn)
    assert classifier.with_input_noise(F, y, 0, 0.2, seed=7)[0] is F


def test_input_noise_shrinks_the_weights_like_a_penalty():
    """Without noise RPROP grows large weights on the useless inputs; noise keeps them small."""
    norms = first_layer_norms_with_one_useful_input('squared_error', [{'noise_copies': 0, 'noise_std': 0.0},
                                                                      {'noise_copies': 10, 'noise_std': 0.5}])
    assert norms[1] < 0.5 * norms[0]


def test_classifier_yaml_round_trip_and_refusals(tmp_path):
    X = np.random.default_rng(1).normal(size=(30, 3))
    y = (X[:, 0] > 0).astype(int)
    s = dict(bank.load_settings(CONFIG)['classifier'], max_iterations=20, validation_folds=3)
    model, curve = classifier.train(X, y, ['a', 'b'], s, seed=2)
    assert curve['validation_accuracy'] and curve['chosen_iterations'] <= 20
    p = tmp_path / 'classifier.yaml'
    classifier.write(str(p), model)
    back = classifier.read(str(p))
    np.testing.assert_array_equal(classifier.predict_proba(back, X), classifier.predict_proba(model, X))
    assert list(back)[:9] == ['format', 'version', 'kind', 'class_names', 'inputs', 'input_scale', 'layers',
                              'output_scale', 'probabilities']
    assert back['kind'] == 'rprop_mlp'
    p.write_text(p.read_text().replace('version: 1', 'version: 2'))
    with pytest.raises(ValueError, match="field 'version'"):
        classifier.read(str(p))


# ---------------------------------------------------------------- preprocessing and evaluation
def test_preprocessing_resizes_with_inter_area_and_normalises():
    m = np.arange(16, dtype=np.float64).reshape(4, 4)
    out = preprocessing.preprocess(m, 2, {'resize': 'inter_area', 'normalisation': 'minmax'})
    np.testing.assert_allclose(out, [[0, 0.2], [0.8, 1]])        # 2x2 block means 2.5, 4.5, 10.5, 12.5
    assert not preprocessing.preprocess(np.full((3, 3), 7.0), 3, {}).any()


def _write_toy_dataset(folder, classes=2, n=6, sizes=None):
    mats, y = toy_data(n_per_class=n, classes=classes)
    if sizes:
        mats = [np.resize(m, (sizes[i % len(sizes)],) * 2) for i, m in enumerate(mats)]
    datasets.write_dataset(str(folder), [f'{i:03d}.yaml' for i in range(len(mats))],
                           [f'g{c}' for c in y], mats)


def _write_sequences(folder, left_hand_x, rng):
    """sequences/<stem>.yaml for every entry of labels.csv: noise, with the left hand present at left_hand_x(label)."""
    import cv2
    ds = datasets.read_dataset(str(folder))
    (folder / 'sequences').mkdir(exist_ok=True)
    for f, label in zip(ds.files, ds.labels):
        seq = (rng.random((6 + rng.integers(4), 34)) * 0.2).astype(np.float32)
        seq[:, 18] = 1.0                                         # left_hand_present
        seq[:, 19] += left_hand_x(label)                         # left_hand_x
        fs = cv2.FileStorage(str(folder / 'sequences' / f), cv2.FILE_STORAGE_WRITE)
        fs.write('format', 'gesture_learning/sequence')
        fs.write('version', 1)
        fs.write('label', label)
        fs.write('mat', seq)
        fs.release()


def test_the_pose_summary_separates_what_the_matrices_cannot(tmp_path):
    """Two classes with matrices from one distribution (a mirror pair's look-alike affinity matrices), told apart only
    by where the left hand is: chance without the pose summary, right with it."""
    rng = np.random.default_rng(3)
    folder = tmp_path / 'mirror'
    mats = [rng.random((6, 6)) for _ in range(16)]
    datasets.write_dataset(str(folder), [f'{i:03d}.yaml' for i in range(16)], ['left', 'right'] * 8, mats)
    _write_sequences(folder, lambda label: -1.0 if label == 'left' else 1.0, rng)
    without = evaluate.evaluate(str(folder), 'kfold:4', 1, small_settings(tmp_path), progress=False)
    with_summary = evaluate.evaluate(str(folder), 'kfold:4', 1,
                                     small_settings(tmp_path, pose_summary={'time_bins': 2, 'spread': False}),
                                     progress=False)
    assert without['accuracy_mean'] <= 0.75
    assert with_summary['accuracy_mean'] == 1.0
    assert with_summary['baselines']['linear_pose_summary']['mean'] == 1.0
    assert with_summary['baselines']['lda_pose_summary']['mean'] == 1.0
    assert len(with_summary['baselines']['lda_pose_summary']['paired_per_seed']) == 1
    assert with_summary['classifier_layers'][0] == 3 + 2 * 4 * 2      # detectors + bins x vertices x (x, y)
    assert 'linear_pose_summary' not in without['baselines'] and 'lda_pose_summary' not in without['baselines']


@pytest.mark.parametrize('lda_inputs', ['detectors_and_pose_summary', 'pose_summary'])
def test_evaluate_trains_the_kind_of_the_settings(tmp_path, lda_inputs):
    """classifier.kind=lda (as --set gives it): the recogniser of every fold is the lda, on both kinds of inputs."""
    rng = np.random.default_rng(3)
    folder = tmp_path / 'mirror'
    datasets.write_dataset(str(folder), [f'{i:03d}.yaml' for i in range(16)], ['left', 'right'] * 8,
                           [rng.random((6, 6)) for _ in range(16)])
    _write_sequences(folder, lambda label: -1.0 if label == 'left' else 1.0, rng)
    s = small_settings(tmp_path, pose_summary={'time_bins': 2, 'spread': False},
                       classifier={'kind': 'lda', 'lda_inputs': lda_inputs})
    r = evaluate.evaluate(str(folder), 'kfold:4', 1, s, progress=False)
    assert r['classifier_kind'] == 'lda' and r['accuracy_mean'] == 1.0


def test_a_matrix_only_dataset_falls_back_to_the_detectors_with_the_default_pose_summary(tmp_path, capsys):
    """Issue #22 (6): a dataset without sequences/ (the thesis' data, the digits) evaluates with the default config:
    the declared pose summary is dropped with one line saying so, and the result is the detectors-only run's."""
    _write_toy_dataset(tmp_path / 'd', n=4)
    declared = bank.EVOLUTION.default('pose_summary.time_bins')
    assert declared > 0
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1,
                          small_settings(tmp_path, pose_summary={'time_bins': declared}), progress=True)
    err = capsys.readouterr().err
    assert err.count('matrix-only dataset') == 1 and 'detector outputs alone' in err
    assert r['pose_summary']['time_bins'] == 0 and 'matrix-only' in r['inputs_note']
    off = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1, small_settings(tmp_path), progress=False)
    assert off['inputs_note'] is None
    assert (r['accuracy_per_seed'], r['classifier_layers']) == (off['accuracy_per_seed'], off['classifier_layers'])


def test_the_pose_summary_without_sequences_is_a_clear_error(tmp_path):
    _write_toy_dataset(tmp_path / 'd', n=4)
    other = bank.EVOLUTION.default('pose_summary.time_bins') + 1  # asked for on purpose, not the default
    with pytest.raises(evaluate.EvaluationError, match=rf'no sequences/.*time_bins is {other}.*time_bins=0'):
        evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1,
                          small_settings(tmp_path, pose_summary={'time_bins': other}), progress=False)
    with pytest.raises(evaluate.EvaluationError, match=r'no sequences/.*lda_inputs pose_summary'):
        evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1,
                          small_settings(tmp_path, pose_summary={'time_bins': 3},
                                         classifier={'kind': 'lda', 'lda_inputs': 'pose_summary'}), progress=False)
    with pytest.raises(bank.SettingsError, match=r"pose_summary.vertices: 'left_foot'"):
        small_settings(tmp_path, pose_summary={'vertices': ['left_foot']})


def test_evaluate_kfold_reports_accuracy_baselines_confusion(tmp_path):
    _write_toy_dataset(tmp_path / 'd', n=6)
    s = small_settings(tmp_path, bank={'detectors': 3, 'generations': 3})
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:3', 2, s, progress=False, figures=str(tmp_path / 'fig'))
    for key in ('accuracy_mean', 'accuracy_std', 'baselines', 'confusion', 'per_class_accuracy'):
        assert key in r
    assert np.array(r['confusion']).sum() == 2 * 12               # every example tested once per seed
    assert set(r['baselines']) >= {'knn1', 'linear', 'dtw_1nn'}
    assert r['accuracy_mean'] >= 0.9                              # the toy classes are easy
    assert all(os.path.getsize(p) < 300_000 for p in r['figures'])


def test_loo_retrains_for_every_held_out_example(tmp_path, monkeypatch):
    _write_toy_dataset(tmp_path / 'd', n=3)
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 2})
    calls = []
    real = bank.evolve_bank
    monkeypatch.setattr(bank, 'evolve_bank', lambda X, y, *a, **k: calls.append(len(y)) or real(X, y, *a, **k))
    r = evaluate.evaluate(str(tmp_path / 'd'), 'loo', 1, s, progress=False)
    assert calls == [5] * 6                                       # 6 examples, 6 banks, each without its example
    assert np.array(r['confusion']).sum() == 6


def test_bad_input_gives_clear_errors(tmp_path):
    s = small_settings(tmp_path)
    empty = tmp_path / 'empty'
    empty.mkdir()
    (empty / 'labels.csv').write_text('file,label\n')
    with pytest.raises(datasets.DatasetError, match='lists no matrices'):
        evaluate.evaluate(str(empty), 'kfold:2', 1, s, progress=False)
    one = tmp_path / 'one'
    _write_toy_dataset(one, classes=1)
    with pytest.raises(evaluate.EvaluationError, match='one class only'):
        evaluate.evaluate(str(one), 'kfold:2', 1, s, progress=False)
    mixed = tmp_path / 'mixed'
    _write_toy_dataset(mixed, sizes=[6, 8])
    s_none = small_settings(tmp_path, preprocessing={'resize': 'none'})
    with pytest.raises(evaluate.EvaluationError, match=r'mixed sizes: 6x6 .*8x8'):
        evaluate.evaluate(str(mixed), 'kfold:2', 1, s_none, progress=False)
    missing = tmp_path / 'missing'
    _write_toy_dataset(missing)
    with open(missing / 'labels.csv', 'a') as f:
        f.write('nope.yaml,g0\n')
    with pytest.raises(datasets.DatasetError, match="missing file 'nope.yaml'"):
        evaluate.evaluate(str(missing), 'kfold:2', 1, s, progress=False)
    with pytest.raises(evaluate.EvaluationError, match='--protocol'):
        evaluate.evaluate(str(mixed), 'kfold:x', 1, s, progress=False)
    # the tool exits non-zero with the message
    env = _tool_env()
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evaluate_dataset'), '--data', str(one),
                        '--protocol', 'kfold:2', '--seeds', '1', '--json', str(tmp_path / 'o.json')],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 1 and 'one class only' in p.stderr


def test_settings_refuse_unknown_fields(tmp_path):
    with pytest.raises(bank.SettingsError, match="unknown field 'bank.generationz'"):
        bank.load_settings(CONFIG, {'bank': {'generationz': 3}})


@pytest.mark.parametrize('field,value', [('noise_copies', -1), ('noise_copies', 2.5), ('noise_std', -0.1),
                                         ('loss', 'hinge'), ('l2_penalty', -1.0), ('l2_penalty', 'much')])
def test_settings_refuse_bad_classifier_settings(field, value):
    with pytest.raises(bank.SettingsError, match=f'classifier.{field}'):
        bank.load_settings(CONFIG, {'classifier': {field: value}})


@pytest.mark.parametrize('size', [16, 32])
def test_evolution_runs_at_larger_substrates(tmp_path, size):
    s = small_settings(tmp_path, substrate={'size': size}, bank={'detectors': 1, 'generations': 2})
    mats, y = toy_data(size=8)
    X = preprocessing.preprocess_all(mats, size, s['preprocessing'])   # 8x8 -> S x S, as the config says
    bk = bank.evolve_bank(X, y, s, seed=3, progress=False)
    assert len(bk['detectors'][0]['weights']) == size * size


def test_paired_comparison_is_mcnemars_exact_test():
    r = evaluate.paired_comparison([True, True, False, False, True], [True, False, True, True, True])
    assert r == {'only_baseline_right': 2, 'only_recogniser_right': 1, 'p_value': 1.0}
    r = evaluate.paired_comparison([False] * 6 + [True] * 4, [True] * 10)
    assert (r['only_baseline_right'], r['only_recogniser_right']) == (6, 0)
    assert r['p_value'] == pytest.approx(2 * 0.5 ** 6)                  # two-sided: 6 of 6 one way
    assert evaluate.paired_comparison([True], [True])['p_value'] == 1.0  # nothing differs
    with pytest.raises(ValueError, match='2 recogniser results but 1'):
        evaluate.paired_comparison([True, False], [True])


def test_dtw_baseline_on_the_sequences_of_the_labels_in_use(tmp_path):
    _write_toy_dataset(tmp_path / 'd', n=6)
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 2})
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1, s, progress=False)
    assert 'no sequences' in r['baselines']['dtw_1nn']['skipped']       # this folder has no feature graphs
    ds = datasets.read_dataset(str(tmp_path / 'd'))
    # sequences whose class is obvious (the left hand a head height apart): DTW-1NN must get them all
    _write_sequences(tmp_path / 'd', lambda label: 1.0 if label == 'g1' else 0.0, np.random.default_rng(0))
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1, s, progress=False)
    assert r['baselines']['dtw_1nn']['mean'] == 1.0
    for name, base in r['baselines'].items():      # the paired counts are those of the two accuracies
        (pair,) = base['paired_per_seed']
        assert r['accuracy_mean'] - base['mean'] == pytest.approx(
            (pair['only_recogniser_right'] - pair['only_baseline_right']) / r['examples']), name
    # a --labels subset gets the baseline on its own rows; a wrong label there is what DTW is measured against
    subset = [(f, l) for f, l in zip(ds.files, ds.labels)][::2]
    (tmp_path / 'sub.csv').write_text('file,label\n' + ''.join(f'{f},{l}\n' for f, l in subset))
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1, s, labels_csv=str(tmp_path / 'sub.csv'), progress=False)
    assert r['examples'] == len(subset) and r['baselines']['dtw_1nn']['mean'] == 1.0
    flipped = [(f, {'g0': 'g1', 'g1': 'g0'}[l]) if i == 0 else (f, l) for i, (f, l) in enumerate(subset)]
    (tmp_path / 'flip.csv').write_text('file,label\n' + ''.join(f'{f},{l}\n' for f, l in flipped))
    r = evaluate.evaluate(str(tmp_path / 'd'), 'kfold:2', 1, s, labels_csv=str(tmp_path / 'flip.csv'), progress=False)
    assert r['baselines']['dtw_1nn']['mean'] < 1.0
    # the tool prints the paired comparisons and writes them
    sets = ['substrate.size=6', f'neat_config={small_ini(tmp_path)}', 'bank.detectors=2', 'bank.generations=2',
            'bank.descriptor_examples=20', 'classifier.max_iterations=40', 'classifier.validation_folds=0',
            'pose_summary.time_bins=0']
    env = _tool_env()
    p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evaluate_dataset'), '--data',
                        str(tmp_path / 'd'), '--protocol', 'kfold:2', '--seeds', '2', '--json', str(tmp_path / 'o.json'),
                        '--quiet'] + [a for kv in sets for a in ('--set', kv)], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert re.search(r'paired with dtw_1nn .*per seed: \d+/\d+ p=[\d.e-]+, \d+/\d+ p=', p.stdout), p.stdout
    assert len(json.loads((tmp_path / 'o.json').read_text())['baselines']['dtw_1nn']['paired_per_seed']) == 2


def test_evaluate_reads_opencv3_era_files(tmp_path):
    folder = tmp_path / 'legacy'
    folder.mkdir()
    mats, y = toy_data(n_per_class=4)
    rows = ['file,label']
    for i, (m, c) in enumerate(zip(mats, y)):
        values = ', '.join(f'{v:.6e}' for v in m.reshape(-1))
        # OpenCV 2/3 style: no '---' after the header, keys in another order
        (folder / f'{i:03d}.txt').write_text(f'%YAML:1.0\nmat: !!opencv-matrix\n   cols: 6\n   data: [ {values} ]\n'
                                             f'   dt: f\n   rows: 6\n')
        rows.append(f'{i:03d}.txt,{"hit" if c else "hug"}')
    (folder / 'labels.csv').write_text('\n'.join(rows) + '\n')
    s = small_settings(tmp_path, bank={'detectors': 2, 'generations': 2})
    r = evaluate.evaluate(str(folder), 'kfold:2', 1, s, progress=False)
    assert r['class_names'] == ['hug', 'hit'] and np.array(r['confusion']).sum() == 8


def test_cpp_recogniser_reads_the_model_files_and_agrees(tmp_path):
    """The C++ reader (recognition part's classify_dataset) gives the same probabilities as the Python contract."""
    tool = built_tool('classify_dataset')
    _write_toy_dataset(tmp_path / 'd', classes=3, n=5)
    _write_sequences(tmp_path / 'd', lambda label: float(label[1:]) - 1.0, np.random.default_rng(5))
    env = _tool_env()
    out = tmp_path / 'models'
    subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'evolve_detectors'), '--data', str(tmp_path / 'd'),
                    '--out', str(out), '--quiet', '--config', CONFIG, '--set', 'bank.detectors=3',
                    '--set', 'bank.generations=3', '--set', 'classifier.max_iterations=30',
                    '--set', 'pose_summary.time_bins=2',
                    '--set', f'neat_config={small_ini(tmp_path)}'], check=True, env=env, capture_output=True)
    p = subprocess.run([tool, str(tmp_path / 'd'), str(out / 'detectors.yaml'), str(out / 'classifier.yaml')],
                       capture_output=True, text=True, check=True)
    rows = [r.split(',') for r in p.stdout.strip().splitlines()[1:]]
    cpp = np.array([[float(v) for v in r[3:]] for r in rows])
    ds = datasets.read_dataset(str(tmp_path / 'd'))
    b = bank.read_bank(str(out / 'detectors.yaml'))
    m = classifier.read(str(out / 'classifier.yaml'))
    # 3 detectors + 2 bins x 4 vertices x (x, y) x (mean, spread)
    assert m['pose_summary']['time_bins'] == 2 and m['pose_summary']['spread'] and m['inputs'] == 3 + 2 * 4 * 2 * 2
    P = evaluate.load_pose_summaries(str(tmp_path / 'd'), ds.files, {'pose_summary': m['pose_summary']})
    F = pose_summary.classifier_inputs(bank.bank_outputs(b, ds.matrices), P)
    np.testing.assert_allclose(cpp, classifier.predict_proba(m, F), atol=1e-6)
