"""The confidence table exactly as thesis §7.1: the update rule on the hand-worked steps of Fig. 26 and the
uniform random tie-break."""
import numpy as np
import pytest
from scipy import stats

from gesture_learning.learning.learners import ConfidenceTable

HUG, HIT = 0, 1            # gestures (rows)
HUG_BACK, EVADE = 0, 1     # reactions (columns)


def one(x):
    return np.array([x])


def test_thesis_fig26_four_iterations():
    t = ConfidenceTable(2, 2, batch=1, seed=0, c=1.0)
    # iteration 1: hug shown and perceived as hug; both confidences 0 -> random pick; say hug back; green
    assert t.choose(one(HUG))[0] in (HUG_BACK, EVADE)
    t.update(one(HUG), one(HUG_BACK), one(True))
    np.testing.assert_array_equal(t.values()[0], [[1, -1], [0, 0]])
    # iteration 2: hit shown and perceived as hit; random pick; say evade; green
    t.update(one(HIT), one(EVADE), one(True))
    np.testing.assert_array_equal(t.values()[0], [[1, -1], [-1, 1]])
    # iteration 3: hug shown but the learner perceives hit -> its row's maximum is evade (no randomness);
    # the demonstrator expected hug back -> red: evade -1 and hug back +1 in the *hit* row
    for seed in range(20):
        t.rng = np.random.default_rng(seed)
        assert t.choose(one(HIT))[0] == EVADE
    t.update(one(HIT), one(EVADE), one(False))
    np.testing.assert_array_equal(t.values()[0], [[1, -1], [0, 0]])
    # iteration 4: hit shown and perceived as hit (tie again -> random); evade is executed but the
    # demonstrator misperceives it as hug back -> red
    t.update(one(HIT), one(EVADE), one(False))
    np.testing.assert_array_equal(t.values()[0], [[1, -1], [1, -1]])
    assert t.updates == 4
    # the misclassifications left the hit row pointing at the wrong reaction
    np.testing.assert_array_equal(t.best()[0], [HUG_BACK, HUG_BACK])


def test_update_with_five_reactions_and_constant_c():
    t = ConfidenceTable(5, 5, batch=1, c=0.25)
    t.update(one(2), one(3), one(True))
    np.testing.assert_allclose(t.values()[0][2], [-0.25, -0.25, -0.25, 0.25, -0.25])
    t.update(one(2), one(3), one(False))
    np.testing.assert_allclose(t.values()[0][2], [0, 0, 0, 0, 0])
    t.update(one(2), one(0), one(False))
    np.testing.assert_allclose(t.values()[0][2], [-0.25, 0.25, 0.25, 0.25, 0.25])
    assert not t.values()[0][[0, 1, 3, 4]].any(), 'only the perceived gesture\'s row changes'
    # ties stay exact with a c that is not a binary fraction (0.1 * 10 != 1.0 in floating point)
    t = ConfidenceTable(1, 2, batch=1, c=0.1)
    for _ in range(10):
        t.update(one(0), one(0), one(True))
        t.update(one(0), one(1), one(True))
    assert t.best()[0][0] == -1


def test_rejects_a_non_positive_step():
    with pytest.raises(ValueError):
        ConfidenceTable(2, 2, c=0.0)


@pytest.mark.parametrize('row', [[0, 0, 0, 0, 0], [2, 2, -4, 2, -2]])
def test_tie_break_is_uniform_among_the_maxima(row):
    n = 30000
    t = ConfidenceTable(1, 5, batch=n, seed=1234)
    t.counts[:, 0, :] = row
    picks = t.choose(np.zeros(n, dtype=int))
    counts = np.bincount(picks, minlength=5)
    tied = np.flatnonzero(np.array(row) == max(row))
    assert counts[np.setdiff1d(np.arange(5), tied)].sum() == 0, 'never picks a non-maximal reaction'
    chi2 = stats.chisquare(counts[tied])
    assert chi2.pvalue > 1e-3, (counts, chi2)
    # repeated single choices (batch 1) are uniform too
    t1 = ConfidenceTable(1, 5, batch=1, seed=99)
    t1.counts[0, 0, :] = row
    single = np.bincount([t1.choose(one(0))[0] for _ in range(5000)], minlength=5)
    assert stats.chisquare(single[tied]).pvalue > 1e-3, single


def test_a_biased_tie_break_would_be_caught():
    """The statistical test above can fail: a first-argmax rule (the original code's) is rejected."""
    picks = np.zeros(30000, dtype=int)  # always the first maximum
    counts = np.bincount(picks, minlength=5)
    assert stats.chisquare(counts).pvalue < 1e-3
