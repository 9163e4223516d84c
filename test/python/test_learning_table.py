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


ROWS = [[0, 0, 0, 0, 0], [2, 2, -4, 2, -2]]


def tie_break_check(row, rng=None):
    """ConfidenceTable.choose on a row with the given confidences (in units of c), 30000 times in one batch and 5000
    times one by one: (picks of non-maximal reactions, chi-square p-value of the batch's picks among the tied maxima,
    the same for the single picks). `rng` replaces the tables' random source (default: their seeded one)."""
    n = 30000
    t = ConfidenceTable(1, 5, batch=n, seed=1234)
    t.counts[:, 0, :] = row
    t1 = ConfidenceTable(1, 5, batch=1, seed=99)
    t1.counts[0, 0, :] = row
    if rng is not None:
        t.rng = t1.rng = rng
    counts = np.bincount(t.choose(np.zeros(n, dtype=int)), minlength=5)
    single = np.bincount([t1.choose(one(0))[0] for _ in range(5000)], minlength=5)
    tied = np.flatnonzero(np.array(row) == max(row))
    wrong = counts[np.setdiff1d(np.arange(5), tied)].sum() + single[np.setdiff1d(np.arange(5), tied)].sum()
    return wrong, stats.chisquare(counts[tied]).pvalue, stats.chisquare(single[tied]).pvalue


@pytest.mark.parametrize('row', ROWS)
def test_tie_break_is_uniform_among_the_maxima(row):
    wrong, p_batch, p_single = tie_break_check(row)
    assert wrong == 0, 'never picks a non-maximal reaction'
    assert p_batch > 1e-3 and p_single > 1e-3, (p_batch, p_single)


class FavourTheFirst:
    """A random source for ConfidenceTable.rng whose numbers favour the first reactions of a row: uniform (seeded)
    plus `bias` times (R - 1 - column); with `uniform=False` only the ramp, i.e. the first maximum always wins (the
    original code's argmax)."""

    def __init__(self, bias, uniform=True):
        self.g, self.bias, self.uniform = np.random.default_rng(7), bias, uniform

    def random(self, shape):
        ramp = self.bias * (shape[-1] - 1 - np.arange(shape[-1]))
        return (self.g.random(shape) if self.uniform else np.zeros(shape)) + ramp


@pytest.mark.parametrize('row', ROWS)
@pytest.mark.parametrize('bias,uniform', [(0.1, False), (0.01, True)],
                         ids=['first_maximum', 'slightly_favours_the_first'])
def test_a_biased_tie_break_would_be_caught(row, bias, uniform):
    """The check above can fail: the same check, on ConfidenceTable.choose drawing from a biased random source,
    rejects the original code's first-argmax rule and also a mild preference (the first of five tied reactions
    picked 0.226 of the time instead of 0.2; of three, 0.354 instead of 0.333)."""
    wrong, p_batch, p_single = tie_break_check(row, FavourTheFirst(bias, uniform))
    assert wrong == 0
    assert p_batch < 1e-3 and p_single < 1e-3, (p_batch, p_single)
