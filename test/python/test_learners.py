"""Each learner's choice and update on fixed seeds, the state round trip, and the emulator's behaviour."""
import json

import numpy as np
import pytest

from gesture_learning.learning import cli
from gesture_learning.learning.emulator import (EmulationConfig, _derangement, emulate, learnability_rules,
                                                soft_margin, summarise)
from gesture_learning.learning.learners import (LEARNERS, BayesMapping, Elimination, Thompson, make_learner)


def one(x):
    return np.array([x])


KINDS = {
    'confidence_table': {},
    'thompson': {'discount': 0.9},
    'elimination': {},
    'bayes': {'accuracy': 0.7},
}


@pytest.mark.parametrize('kind', sorted(KINDS))
def test_same_seed_same_choices_and_state_round_trip(kind):
    def drive(learner, steps, rng):
        out = []
        for _ in range(steps):
            rows = rng.integers(5, size=4)
            r = learner.choose(rows)
            learner.update(rows, r, rng.random(4) < 0.4)
            out.append(r)
        return np.array(out)
    a = make_learner(kind, 5, 5, batch=4, seed=11, **KINDS[kind])
    b = make_learner(kind, 5, 5, batch=4, seed=11, **KINDS[kind])
    np.testing.assert_array_equal(drive(a, 30, np.random.default_rng(1)), drive(b, 30, np.random.default_rng(1)))
    # through JSON and into a fresh learner: it continues exactly as the original does
    c = make_learner(kind, 5, 5, batch=4, seed=999, **KINDS[kind])
    c.load_state_dict(json.loads(json.dumps(a.state_dict())))
    assert c.updates == a.updates == 30
    np.testing.assert_array_equal(c.values(), a.values())
    np.testing.assert_array_equal(drive(c, 20, np.random.default_rng(2)), drive(a, 20, np.random.default_rng(2)))


def test_state_of_another_learner_is_refused():
    t = make_learner('thompson', 3, 3)
    with pytest.raises(ValueError, match='kind'):
        make_learner('confidence_table', 3, 3).load_state_dict(t.state_dict())
    with pytest.raises(ValueError, match='n_gestures'):
        make_learner('thompson', 4, 3).load_state_dict(t.state_dict())


def test_unknown_kind_and_bad_parameters_fail_loudly():
    with pytest.raises(ValueError, match='unknown learner'):
        make_learner('ucb', 2, 2)
    with pytest.raises(ValueError, match='bad parameters'):
        make_learner('thompson', 2, 2, c=1.0)
    with pytest.raises(ValueError):
        make_learner('bayes', 3, 4, hypotheses='bijection')


def test_thompson_counts_and_discount():
    t = Thompson(2, 3, batch=1, seed=0, discount=0.5)
    t.update(one(1), one(2), one(True))
    t.update(one(1), one(0), one(False))
    np.testing.assert_allclose(t.successes[0, 1], [0, 0, 0.5])
    np.testing.assert_allclose(t.failures[0, 1], [1, 0, 0])
    assert not t.successes[0, 0].any()
    np.testing.assert_allclose(t.values()[0, 1], [1 / 3, 0.5, 1.5 / 2.5])
    # the sampled choice follows the evidence: after many greens on reaction 2 it is (almost) always chosen
    t = Thompson(1, 3, batch=1, seed=3)
    for _ in range(30):
        t.update(one(0), one(2), one(True))
        t.update(one(0), one(1), one(False))
    picks = [t.choose(one(0))[0] for _ in range(200)]
    assert picks.count(2) > 190


def test_elimination_never_repeats_a_failure_and_uses_the_bijection():
    e = Elimination(3, 3, batch=1, seed=4)
    mapping = [2, 0, 1]
    tried = {g: [] for g in range(3)}
    for step in range(12):
        g = step % 3
        r = int(e.choose(one(g))[0])
        green = r == mapping[g]
        if not green:
            assert r not in tried[g], 'repeated a reaction that failed'
        tried[g].append(r)
        e.update(one(g), one(r), one(green))
    np.testing.assert_array_equal(e.best()[0], mapping)
    # bijection: a reaction confirmed for gesture 0 is never tried for another gesture
    e = Elimination(3, 3, batch=200, seed=1)
    e.update(np.zeros(200, dtype=int), np.full(200, 2), np.ones(200, dtype=bool))
    assert (e.choose(np.ones(200, dtype=int)) != 2).all()
    assert (e.choose(np.zeros(200, dtype=int)) == 2).all()


def test_bayes_update_uses_the_noise_model():
    b = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.8)
    m0 = b.values()[0]
    np.testing.assert_allclose(m0, 1 / 3)
    b.update(one(0), one(1), one(True))
    m = b.values()[0]
    np.testing.assert_allclose(m.sum(axis=0), 1)   # a permutation: every reaction belongs to one gesture
    np.testing.assert_allclose(m.sum(axis=1), 1)
    assert m[0, 1] > 1 / 3 and m[1, 1] < 1 / 3 and m[2, 1] < 1 / 3
    # a red at (almost) perfect accuracy rules the reaction out for that gesture
    b = BayesMapping(3, 3, batch=1, seed=0, accuracy=1.0)
    b.update(one(0), one(1), one(False))
    assert b.values()[0][0, 1] < 1e-4
    # with class probabilities, the evidence goes to the gesture the recogniser believes in
    b = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.8)
    probs = np.array([[0.05, 0.05, 0.9]])  # labelled gesture 0 (argmax would be 2, but the row is what was labelled)
    b.update(one(0), one(1), one(True), probs)
    m = b.values()[0]
    assert m[2, 1] > m[0, 1], m
    # ignoring the probabilities (hard labels) puts it on the labelled row instead
    h = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.8, use_probabilities=False)
    h.update(one(0), one(1), one(True), probs)
    assert h.values()[0][0, 1] > h.values()[0][2, 1]


def test_bayes_thompson_choice_follows_the_posterior():
    b = BayesMapping(4, 4, batch=1000, seed=2, accuracy=0.9)
    rows = np.zeros(1000, dtype=int)
    for _ in range(3):
        b.update(rows, np.full(1000, 3), np.ones(1000, dtype=bool))
    picks = np.bincount(b.choose(rows), minlength=4) / 1000
    assert abs(picks[3] - b.values()[0][0, 3]) < 0.05, (picks, b.values()[0][0])
    ind = BayesMapping(4, 4, batch=1, seed=2, accuracy=0.9, hypotheses='independent')
    ind.update(one(0), one(3), one(True))
    assert ind.values()[0][0, 3] > 0.25 and np.allclose(ind.values()[0][1], 0.25)


@pytest.mark.parametrize('policy', BayesMapping.POLICIES)
def test_every_bayes_policy_exploits_strong_evidence(policy):
    b = BayesMapping(3, 3, batch=300, seed=8, accuracy=0.9, policy=policy)
    rows = np.zeros(300, dtype=int)
    first = b.choose(rows)
    assert set(np.unique(first)) == {0, 1, 2}, 'no evidence yet: every reaction gets tried'
    for _ in range(6):
        b.update(rows, np.full(300, 2), np.ones(300, dtype=bool))
    assert (b.choose(rows) == 2).mean() > 0.8


def test_learnability_rules():
    mapping = np.array([[0, 1]])
    good = np.array([[[3., -3.], [-2., 2.]]])
    r1, r2 = learnability_rules(good, mapping, margin=1.0)
    assert r1[0] and r2[0]
    flipped = -good   # the thesis' K = 2 failure: signs flipped
    r1, r2 = learnability_rules(flipped, mapping, margin=1.0)
    assert not r1[0] and not r2[0]
    positive = np.array([[[9., 5.], [4., 8.]]])   # the thesis' K = 5 failure mode: wrong ones positive
    r1, r2 = learnability_rules(positive, mapping, margin=1.0)
    assert r1[0] and not r2[0]


def test_derangement_moves_every_gesture():
    d = _derangement(np.random.default_rng(0), 5, 300)
    assert (d != np.arange(5)).all()
    assert (np.sort(d, axis=1) == np.arange(5)).all()


def test_soft_recogniser_has_the_requested_accuracy():
    mu = soft_margin(0.6, 5)
    rng = np.random.default_rng(0)
    s = rng.standard_normal((40000, 5))
    s[:, 0] += mu
    assert abs((s.argmax(axis=1) == 0).mean() - 0.6) < 0.01


def cfg(**kw):
    base = dict(gestures=5, accuracy=0.8, iterations=200, seeds=60, seed=0)
    base.update(kw)
    return EmulationConfig(**base)


def test_emulator_is_reproducible_and_pairs_learners():
    a = summarise(emulate(cfg(), 'thompson'))
    b = summarise(emulate(cfg(), 'thompson'))
    a.pop('seconds'), b.pop('seconds')
    assert a == b
    c = summarise(emulate(cfg(seed=1), 'thompson'))
    assert c['green_rate'] != a['green_rate']


def test_emulator_learns_at_full_accuracy_and_not_without_signal():
    for learner in ('confidence_table', 'thompson', 'elimination', 'bayes'):
        s = summarise(emulate(cfg(accuracy=1.0), learner))
        assert s['rows_correct_mean'] == 1.0 and s['full_mapping_rate'] == 1.0, learner
    # at accuracy 1/K the light carries no information: nobody may beat chance (0.2) by much
    for learner in ('thompson', 'bayes'):
        s = summarise(emulate(cfg(accuracy=0.2, seeds=200), learner))
        assert s['rows_correct_mean'] < 0.3, (learner, s['rows_correct_mean'])


def test_elimination_is_the_yardstick_at_full_accuracy():
    e = summarise(emulate(cfg(accuracy=1.0, seeds=200, iterations=100), 'elimination'))
    t = summarise(emulate(cfg(accuracy=1.0, seeds=200, iterations=100), 'confidence_table'))
    assert e['first_full_mapping_median'] < t['first_full_mapping_median']


def test_original_code_variant_flips_the_sign_for_two_gestures():
    """original_code_notes §4: K = 2, p = 0.4 -> diagonal ~ -13, off-diagonal ~ +13 after 499 iterations."""
    r = emulate(EmulationConfig(gestures=2, accuracy=0.4, iterations=499, seeds=200, noise='original'))
    diag = r.final_values[:, [0, 1], [0, 1]].mean()
    off = r.final_values[:, [0, 1], [1, 0]].mean()
    assert diag < -5 and off > 5, (diag, off)
    r = emulate(EmulationConfig(gestures=5, accuracy=1.0, iterations=499, seeds=50, noise='original'))
    assert (r.final_best == np.arange(5)).all()


def test_hazard_keeps_every_mapping_possible_and_follows_drift():
    b = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.95, hazard=0.01)
    n = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.95, hazard=0.0)   # no drift filter
    for _ in range(200):
        b.update(one(0), one(0), one(True))
        n.update(one(0), one(0), one(True))
    # with a hazard, every mapping keeps about h/M times one observation's likelihood ratio (p0/p1 ~ 0.05)
    assert b._posterior()[0].min() > 1e-5, 'a switch is always possible'
    assert n._posterior()[0].min() < 1e-100
    fast = summarise(emulate(cfg(accuracy=0.8, iterations=600, drift_at=300), 'switching_bayes'))
    slow = summarise(emulate(cfg(accuracy=0.8, iterations=600, drift_at=300), 'bayes'))
    assert fast['recovered_rate'] > 0.9 > slow['recovered_rate'], (fast, slow)


def test_drift_and_noisy_feedback_are_reported():
    s = summarise(emulate(cfg(accuracy=0.9, iterations=400, drift_at=200), 'discounted_bayes'))
    assert s['recovered_rate'] > 0.8 and 0 < s['recovery_median'] < 200
    stuck = summarise(emulate(cfg(accuracy=0.9, iterations=400, drift_at=200), 'elimination'))
    assert stuck['recovered_rate'] < s['recovered_rate']
    # A misread light misleads the learner (the bayes learner knows the error rate, but each light tells it less):
    # it learns later and earns fewer real greens. Same seed, so both face the same gestures (paired); measured
    # 0.546 against 0.608, and the whole mapping right after 72 against 33 interactions (medians).
    noisy = summarise(emulate(cfg(feedback_error=0.2), 'bayes'))
    clean = summarise(emulate(cfg(), 'bayes'))
    assert noisy['feedback_error'] == 0.2 and clean['feedback_error'] == 0.0
    assert noisy['green_rate'] < clean['green_rate'] - 0.03, (noisy['green_rate'], clean['green_rate'])
    assert noisy['first_full_mapping_median'] > clean['first_full_mapping_median'], (
        noisy['first_full_mapping_median'], clean['first_full_mapping_median'])


def test_cli_writes_the_issue_keys(tmp_path, capsys):
    out = tmp_path / 'o.json'
    assert cli.main(['--gestures', '3', '--accuracy', '0.7', '--iterations', '50', '--learner', 'bayes',
                     '--seeds', '10', '--json', str(out), '--param', 'policy=top_two']) == 0
    d = json.loads(out.read_text())
    for key in ('rows_correct_mean', 'full_mapping_rate', 'first_full_mapping_median', 'green_rate'):
        assert key in d
    assert d['learner_params'] == {'policy': 'top_two'}
    assert cli.main(['--learner', 'nope']) == 2
    assert cli.main(['--accuracy', '1.5']) == 2
    assert 'emulate_learning:' in capsys.readouterr().err


def test_every_kind_is_in_the_registry():
    assert set(LEARNERS) == {'confidence_table', 'thompson', 'elimination', 'bayes'}


def test_a_known_confusion_matrix_is_used():
    from gesture_learning.learning.emulator import pairwise_confusion
    c = pairwise_confusion(0.6, 3)   # actual g is perceived as g (0.6) or g + 1 (0.4)
    b = BayesMapping(3, 3, batch=1, seed=0, accuracy=0.6, confusion=c.tolist())
    np.testing.assert_allclose(b._w_of_row[1], [0.4, 0.6, 0.0], atol=1e-5)  # perceived 1: actual 1 or 0
    with pytest.raises(ValueError, match='confusion'):
        BayesMapping(3, 3, confusion=[[1, 0], [0, 1]])
    # in the emulator, knowing the matrix beats assuming uniform errors
    known = summarise(emulate(cfg(accuracy=0.5, noise='pairwise', seeds=100, iterations=300), 'bayes'))
    uniform = summarise(emulate(cfg(accuracy=0.5, noise='pairwise', seeds=100, iterations=300),
                                'bayes_uniform_confusion'))
    assert known['rows_correct_mean'] > uniform['rows_correct_mean'] + 0.2, (known, uniform)


def test_report_progress_counts_every_emulation(tmp_path, capsys):
    """The --report progress bar ends exactly full: report_runs() matches what report() runs (a section added to
    one and not the other fails here)."""
    out = cli.report(str(tmp_path), str(tmp_path), seeds=2, iterations=60, progress=True)
    assert out['runs'] == cli.report_runs()
    err = capsys.readouterr().err
    assert f'{cli.report_runs()}/{cli.report_runs()}' in err
